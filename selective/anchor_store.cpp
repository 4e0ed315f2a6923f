// anchor_store.cpp: the anchors' values by cell row, spilled to a temporary file (anchor_store.h).
#include "selective/anchor_store.h"

#include "rtrace_core/error.h"

#include <algorithm>

namespace qsr {

// On file a row is its values' count, each value's column (as a uint32), then the values, in
// column order and within a column in the order they were added.

void AnchorStore::add(int cx, int cy, const AnchorValue& v) {
    std::lock_guard<std::mutex> lk(mu_);
    if (cy < committed_)
        throw rt::Error(rt::ErrorKind::Internal, "an anchor's value added to a committed row");
    live_[cy].push_back(Added{static_cast<uint32_t>(cx), v});
}

void AnchorStore::commit_below(int cy) {
    std::lock_guard<std::mutex> lk(mu_);
    cy = std::min(cy, ch_);
    if (at_.empty()) at_.push_back(0);
    for (; committed_ < cy; ++committed_) {
        std::vector<Added> a;
        if (auto it = live_.find(committed_); it != live_.end())
            a = std::move(it->second), live_.erase(it);
        // One thread adds a cell's values, in its order; rows fill from several at once.
        std::stable_sort(a.begin(), a.end(),
                         [](const Added& p, const Added& q) { return p.x < q.x; });
        const uint32_t n = static_cast<uint32_t>(a.size());
        std::vector<uint32_t> xs(n);
        std::vector<AnchorValue> vs(n);
        for (uint32_t i = 0; i < n; ++i)
            xs[i] = a[i].x, vs[i] = a[i].v;
        spill_.append(&n, sizeof n);
        spill_.append(xs.data(), xs.size() * sizeof(uint32_t));
        spill_.append(vs.data(), vs.size() * sizeof(AnchorValue));
        at_.push_back(spill_.size());
    }
}

const AnchorStore::Row& AnchorStore::row(int cy) {
    std::lock_guard<std::mutex> lk(mu_);
    return row_locked(cy);
}

void AnchorStore::rows(int y0, int y1, const Row** out) {
    std::lock_guard<std::mutex> lk(mu_);
    for (int y = y0; y <= y1; ++y) out[y - y0] = &row_locked(y);
}

const AnchorStore::Row& AnchorStore::row_locked(int cy) {
    if (cy < 0 || cy >= committed_) return empty_;
    std::unique_ptr<Row>& r = read_[cy];
    if (r) return *r;
    r = std::make_unique<Row>();
    uint64_t at = at_[static_cast<size_t>(cy)];
    uint32_t n = 0;
    spill_.read(at, &n, sizeof n);
    if (n == 0) return *r;
    at += sizeof n;
    std::vector<uint32_t> xs(n);
    spill_.read(at, xs.data(), n * sizeof(uint32_t));
    r->v.resize(n);
    spill_.read(at + n * sizeof(uint32_t), r->v.data(), n * sizeof(AnchorValue));
    r->start.assign(static_cast<size_t>(cw_) + 1, 0);
    for (uint32_t x : xs)
        ++r->start[x + 1];
    for (int x = 0; x < cw_; ++x)
        r->start[x + 1] += r->start[x];
    return *r;
}

void AnchorStore::release_below(int cy) {
    std::lock_guard<std::mutex> lk(mu_);
    read_.erase(read_.begin(), read_.lower_bound(cy));
}

size_t AnchorStore::rows_held() const {
    std::lock_guard<std::mutex> lk(mu_);
    return live_.size() + read_.size();
}

} // namespace qsr
