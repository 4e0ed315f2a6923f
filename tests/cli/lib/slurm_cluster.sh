# slurm_cluster.sh: a single-node Slurm cluster of a test's own, on the loopback address only;
# sourced by tests/cli/farm_slurm.sh (this folder is not globbed as a test).
#   slurm_missing      prints what is not installed (munged, slurmctld, slurmd, sbatch...), if any
#   slurm_start DIR    a munge key, munged, slurm.conf, slurmctld and slurmd, all in DIR (made
#                      here), and exports SLURM_CONF; returns non-zero (and prints the daemons'
#                      last log lines) when the node does not come up idle in 20 s
#   slurm_stop         cancels this cluster's jobs and stops every daemon it started (TERM, then
#                      KILL after 5 s); safe to call twice and from an EXIT trap
# Every daemon talks over 127.0.0.1 alone: SlurmctldHost and NodeAddr are 127.0.0.1 (named
# localhost, which /etc/hosts resolves, so no name is looked up elsewhere), munged's origin is
# 127.0.0.1, and the two ports are free ones of the loopback address.
slurm_pids=()
slurm_dir=
slurm_up=0
slurm_life=${SLURM_TEST_LIFE:-280} # seconds a daemon may live at most

slurm_missing() {
	local t miss=()
	for t in munged slurmctld slurmd sbatch squeue sinfo scontrol scancel; do
		command -v "$t" >/dev/null 2>&1 || [ -x "/usr/sbin/$t" ] || miss+=("$t")
	done
	echo "${miss[*]}"
}

# A TCP port of 127.0.0.1 that nothing listens on (a connection to it is refused).
slurm_free_port() {
	local p
	for p in "$@"; do
		if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then
			echo "$p"
			return 0
		fi
	done
	return 1
}

slurm_start() {
	slurm_dir=$1
	mkdir -p "$slurm_dir/state" "$slurm_dir/spool" || return 1
	# munged wants every folder above its socket searchable by all: the test's own folders.
	chmod 755 "$slurm_dir" "$(dirname "$slurm_dir")"
	PATH=$PATH:/usr/sbin
	dd if=/dev/urandom of="$slurm_dir/munge.key" bs=1024 count=1 2>/dev/null
	chmod 400 "$slurm_dir/munge.key"
	# Each daemon under timeout: should the test itself be killed (ctest's timeout), they still end.
	timeout -k 5 "$slurm_life" munged -F --origin=127.0.0.1 --socket="$slurm_dir/munge.sock" --key-file="$slurm_dir/munge.key" \
		--pid-file="$slurm_dir/munged.pid" --log-file="$slurm_dir/munged.log" \
		--seed-file="$slurm_dir/munged.seed" >"$slurm_dir/munged.out" 2>&1 &
	slurm_pids+=($!)
	local base=$((20000 + ($$ * 7) % 30000)) ports p1 p2
	ports=$(seq "$base" $((base + 200)))
	p1=$(slurm_free_port $ports) || return 1
	p2=$(slurm_free_port $(seq $((p1 + 1)) $((p1 + 200)))) || return 1
	cat >"$slurm_dir/slurm.conf" <<-CONF
		ClusterName=qsrtest
		SlurmctldHost=localhost(127.0.0.1)
		SlurmctldPort=$p1
		SlurmdPort=$p2
		SlurmUser=root
		SlurmdUser=root
		AuthType=auth/munge
		AuthInfo=socket=$slurm_dir/munge.sock
		CredType=cred/munge
		StateSaveLocation=$slurm_dir/state
		SlurmdSpoolDir=$slurm_dir/spool
		SlurmctldPidFile=$slurm_dir/slurmctld.pid
		SlurmdPidFile=$slurm_dir/slurmd.pid
		SlurmctldLogFile=$slurm_dir/slurmctld.log
		SlurmdLogFile=$slurm_dir/slurmd.log
		ProctrackType=proctrack/linuxproc
		TaskPlugin=task/none
		JobAcctGatherType=jobacct_gather/none
		AccountingStorageType=accounting_storage/none
		SelectType=select/cons_tres
		SelectTypeParameters=CR_Core
		SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
		MpiDefault=none
		ReturnToService=2
		SlurmdParameters=config_overrides
		NodeName=localhost NodeAddr=127.0.0.1 NodeHostname=localhost CPUs=4 State=UNKNOWN
		PartitionName=qsr Nodes=localhost Default=YES MaxTime=INFINITE State=UP
	CONF
	export SLURM_CONF=$slurm_dir/slurm.conf
	local end=$((SECONDS + 5))
	while [ ! -S "$slurm_dir/munge.sock" ]; do
		if [ $SECONDS -ge $end ] || ! kill -0 "${slurm_pids[0]}" 2>/dev/null; then
			echo "slurm_start: munged did not start:"
			tail -n 3 "$slurm_dir/munged.out"
			return 1
		fi
		sleep 0.1
	done
	timeout -k 5 "$slurm_life" slurmctld -D -i >"$slurm_dir/slurmctld.out" 2>&1 &
	slurm_pids+=($!)
	timeout -k 5 "$slurm_life" slurmd -D -N localhost >"$slurm_dir/slurmd.out" 2>&1 &
	slurm_pids+=($!)
	end=$((SECONDS + 20))
	while [ $SECONDS -lt $end ]; do
		if [ "$(timeout 3 sinfo -h -o '%T' 2>/dev/null)" = idle ]; then
			slurm_up=1
			return 0
		fi
		sleep 0.25
	done
	echo "slurm_start: the node did not come up idle in 20 s:"
	tail -n 5 "$slurm_dir"/munged.out "$slurm_dir"/slurmctld.out "$slurm_dir"/slurmd.out "$slurm_dir"/*.log 2>/dev/null
	return 1
}

slurm_stop() {
	[ ${#slurm_pids[@]} -eq 0 ] && return 0
	local p i alive end
	if [ "$slurm_up" = 1 ]; then # the jobs first, so that no task outlives the daemons
		timeout 3 scancel -u "$(id -un)" 2>/dev/null
		end=$((SECONDS + 5))
		while [ $SECONDS -lt $end ] && [ -n "$(timeout 2 squeue -h 2>/dev/null)" ]; do sleep 0.1; done
	fi
	slurm_up=0
	# slurmd and slurmctld first (their stepd and jobs with them), munged last.
	for p in $(printf '%s\n' "${slurm_pids[@]}" | tac); do
		kill -TERM "$p" 2>/dev/null || continue
		for i in $(seq 1 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
		kill -0 "$p" 2>/dev/null && kill -KILL "$p" 2>/dev/null
		wait "$p" 2>/dev/null
	done
	alive=$(for p in "${slurm_pids[@]}"; do kill -0 "$p" 2>/dev/null && echo "$p"; done)
	slurm_pids=()
	[ -z "$alive" ] || echo "slurm_stop: still running: $alive"
}
