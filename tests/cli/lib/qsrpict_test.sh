# qsrpict_test.sh: what the qsrpict command-line tests share; sourced by tests/cli/*.sh (this
# folder is not globbed as a test). Leaves the caller in a fresh temporary folder (removed on exit)
# holding the reference Cornell box (cornell.rad, cornell.vf), with:
#   $bin $data  QSR_BIN and QSR_DATA;  $q  the qsrpict under test
#   ok TEXT / bad TEXT  report a check (bad sets $fail, the script's exit status)
#   expect STATUS MESSAGE COMMAND...  COMMAND exits with STATUS, says exactly MESSAGE (one line) on
#                       stderr and writes nothing on stdout
#   body PIC / hdr PIC  a picture's pixel data / header;  hval PIC VAR  a header variable's value
#   pgm W H V  a binary PGM of W x H pixels of value V (0-255) on stdout
bin=${QSR_BIN:?}; data=${QSR_DATA:?}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
fail=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; fail=1; }
expect() {
	local want=$1 msg=$2; shift 2
	"$@" > out.hdr 2> err.txt; local rc=$?
	local got; got=$(cat err.txt)
	if [ $rc -eq "$want" ] && [ "$got" = "$msg" ] && [ ! -s out.hdr ]; then ok "$msg"; else bad "$* -> rc $rc, stderr '$got' (want $want '$msg')"; fi
}
cp "$data/reference/cornell/cornell.rad" "$data/reference/cornell/cornell.vf" .
q="$bin/qsrpict"
body() { sed '1,/^$/d' "$1"; }
hdr() { sed '/^$/q' "$1"; }
hval() { hdr "$1" | sed -n "s/^$2= *//p" | tail -n 1; }
pgm() { printf 'P5\n%d %d\n255\n' "$1" "$2"; head -c $(($1 * $2)) /dev/zero | tr '\0' "\\$(printf %03o "$3")"; }
