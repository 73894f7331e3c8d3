#include "correlator.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace edmd {

void CorrelationSums::resize(int block_count) {
    blocks = block_count;
    const std::size_t n = lags() * static_cast<std::size_t>(blocks);
    vacf.assign(9 * n, 0.0);
    msd.assign(3 * n, 0.0);
    origins.assign(n, 0);
}

namespace {

constexpr std::size_t lanes = kernels::lanes;
// Spheres summed together: a tile's lines of every column the batch reads (some 300 kB at the
// paper's shape) stay in the second-level cache while the lag groups pass over it, 16 spheres at a
// time (correlator_kernels.cpp). 64 and 1024 were slower at N = 500 and 32000.
constexpr std::size_t tile = 256;

// Floats from one column to the next: whole lanes (64 bytes), and an odd number of them. With an
// even number (N = 500 gives 512 floats, 2 kB) the columns a chunk of 16 spheres reads, at the same
// offset of arrays 2 kB apart, fall into two or four of the first-level cache's 64 sets and evict
// each other; with an odd number they spread over all of them.
std::size_t column_stride(int particles) {
    std::size_t chunks = (static_cast<std::size_t>(std::max(particles, 1)) + lanes - 1) / lanes;
    if (chunks % 2 == 0) ++chunks;
    return chunks * lanes;
}

}  // namespace

Correlator::Correlator(int particles, const CorrelatorShape& shape, int blocks)
    : particles_(particles), stride_(column_stride(particles)),
      shape_(shape) {
    const int p = shape.points, m = shape.averaging;
    if (particles < 1 || shape.levels < 1 || p < 2 || shape.batch < 1 || blocks < 1 || !(shape.interval > 0.0))
        throw std::invalid_argument("Correlator: need particles, levels, batch and blocks >= 1, points >= 2 and a "
                                    "positive interval");
    if (shape.levels > 1 && (m < 2 || p < 2 * m || p % m != 0))
        throw std::invalid_argument("Correlator: need averaging >= 2 and points a multiple of averaging, at least "
                                    "twice it");
    const int top = shape.levels - 1;
    // The samples a level's values must cover beyond the lags: the batch being summed, and in the
    // background the next one, written meanwhile.
    const std::int64_t span = shape.summing == Summing::now ? shape.batch : 2 * std::int64_t{shape.batch};
    std::int64_t scale = 1;
    for (int l = 0; l < shape.levels; ++l) {
        Level level;
        level.scale = scale;
        level.first_lag = static_cast<int>(sums_.lag_steps.size());
        for (int j = l == 0 ? 0 : p / m; j < p; ++j) sums_.lag_steps.push_back(j * scale);
        // The values it may still need: the multiples of m^l from p m^l before the batch's first
        // sample to its last, less those that belong to the levels above (every m-th).
        const std::int64_t multiples = p + 1 + (span - 1) / scale;
        level.slots = static_cast<int>(l == top ? multiples : multiples - multiples / m);
        levels_.push_back(std::move(level));
        if (l < top && scale > (std::int64_t{1} << 50) / m)
            throw std::invalid_argument("Correlator: the longest lag overflows (fewer levels)");
        scale *= m;
    }
    velocity_slots_ = static_cast<int>(p - 1 + span);
    velocity_.assign(static_cast<std::size_t>(velocity_slots_) * 3 * stride_, 0.0f);
    origin_.assign(3 * stride_, 0.0f);
    sums_.resize(blocks);
    if (shape.summing != Summing::now) helper_ = std::make_unique<BackgroundTask>(shape.summing == Summing::deferred);
}

CorrelatorShape Correlator::exact_shape(int lags, double interval, Summing summing) {
    CorrelatorShape shape;
    shape.levels = 1;
    shape.points = lags;
    shape.interval = interval;
    shape.summing = summing;
    return shape;
}

int Correlator::level_of(std::int64_t sample) const {
    const int top = shape_.levels - 1;
    int level = 0;
    while (level < top && sample % (levels_[level].scale * shape_.averaging) == 0) ++level;
    return level;
}

// Where a sample's D lives: its level's values (the origin's for the first sample) and the offset
// of its slot. A level's values are numbered in time order: below the top, q = s / m^l skips the
// multiples of m, which live above.
std::pair<int, std::size_t> Correlator::place_of(std::int64_t sample) const {
    if (sample == 0) return {-1, 0};
    const int l = level_of(sample);
    const Level& level = levels_[l];
    const std::int64_t q = sample / level.scale;
    const std::int64_t index = l + 1 == shape_.levels ? q : q - q / shape_.averaging;
    return {l, static_cast<std::size_t>(index % level.slots) * 3 * stride_};
}

float* Correlator::displacement_slot(std::int64_t sample) {
    const auto [l, offset] = place_of(sample);
    if (l < 0) return origin_.data();
    Level& level = levels_[l];
    if (level.values.empty()) level.values.assign(static_cast<std::size_t>(level.slots) * 3 * stride_, 0.0f);
    return level.values.data() + offset;
}

const float* Correlator::displacement(std::int64_t sample) const {
    const auto [l, offset] = place_of(sample);
    return l < 0 ? origin_.data() : levels_[l].values.data() + offset;
}

const float* Correlator::velocity(std::int64_t sample) const {
    return velocity_.data() + static_cast<std::size_t>(sample % velocity_slots_) * 3 * stride_;
}

void Correlator::set_reference(std::vector<Vec3> displacement) {
    if (samples_ != 0 || displacement.size() != static_cast<std::size_t>(particles_))
        throw std::logic_error("Correlator: the reference is the first sample's D, one per particle");
    reference_ = std::move(displacement);
}

SampleSlot Correlator::slot() {
    if (reference_.empty()) throw std::logic_error("Correlator: set the reference before the first sample");
    float* v = velocity_.data() + static_cast<std::size_t>(samples_ % velocity_slots_) * 3 * stride_;
    float* d = displacement_slot(samples_);
    return {{v, v + stride_, v + 2 * stride_}, {d, d + stride_, d + 2 * stride_}};
}

void Correlator::commit(int block) {
    if (block < 0 || block >= sums_.blocks) throw std::logic_error("Correlator: block out of range");
    if (samples_ > summed_ && block != batch_block_) sum_batch();  // a batch lies in one block
    batch_block_ = block;
    ++samples_;
    if (samples_ - summed_ >= shape_.batch) sum_batch();
}

void Correlator::add(const std::vector<Vec3>& velocity, const std::vector<Vec3>& displacement, int block) {
    if (needs_reference()) set_reference(displacement);
    const SampleSlot s = slot();
    for (int i = 0; i < particles_; ++i)
        for (int a = 0; a < 3; ++a) {
            s.velocity[a][i] = static_cast<float>(velocity[i][a]);
            s.displacement[a][i] = static_cast<float>(displacement[i][a] - reference_[i][a]);
        }
    commit(block);
}

// Every pair whose newer sample is in the batch, lag by lag: level 0 pairs (s, s − j) for j < points;
// level l > 0, at each sample s of the batch on its grid (n = s / m^l), the lags j m^l for
// j = points/m .. points − 1 whose older window starts at or after the first sample (n ≥ j + 1).
void Correlator::add_lag(const LagTerms& lag, const kernels::LagRun& run) {
    lags_.push_back(lag);
    runs_.push_back(run);
}

void Correlator::sum_batch() {
    const std::int64_t first = summed_, end = samples_;
    const int block = batch_block_;
    summed_ = samples_;
    if (first == end) return;
    if (helper_)
        helper_->start([this, first, end, block] { sum_range(first, end, block); });
    else
        sum_range(first, end, block);
}

void Correlator::sum_range(std::int64_t first, std::int64_t end, int block) {
    const int p = shape_.points, m = shape_.averaging;
    terms_.clear();
    lags_.clear();
    runs_.clear();
    // The level-0 columns of every sample the batch reaches back to, looked up once.
    const std::int64_t oldest = std::max<std::int64_t>(0, first - (p - 1));
    columns_.clear();
    for (std::int64_t s = oldest; s < end; ++s) columns_.insert(columns_.end(), {velocity(s), displacement(s)});
    for (int j = 0; j < p; ++j) {
        const std::int64_t from = std::max<std::int64_t>(first, j);
        if (from < end)
            add_lag({j, false, 1.0}, {static_cast<std::size_t>(from - oldest), static_cast<std::size_t>(end - from),
                                      static_cast<std::size_t>(j)});
    }
    for (int l = 1; l < shape_.levels; ++l) {
        const std::int64_t w = levels_[l].scale;
        const std::int64_t on_grid = (first + w - 1) / w * w;  // the batch's first sample on this level's grid
        if (on_grid >= end) break;                            // and none on the coarser grids either
        // The D columns of the grid's samples the batch reaches back to, looked up once.
        const std::int64_t grid_oldest = std::max<std::int64_t>(0, on_grid - p * w);
        grid_.clear();
        for (std::int64_t s = grid_oldest; s < end; s += w) grid_.push_back(displacement(s));
        auto d = [&](std::int64_t s) { return grid_[static_cast<std::size_t>((s - grid_oldest) / w)]; };
        const double window = static_cast<double>(w) * shape_.interval;
        for (int j = p / m; j < p; ++j) {
            const std::size_t begin = terms_.size() / 4;
            for (std::int64_t s = std::max(on_grid, (j + 1) * w); s < end; s += w)
                terms_.insert(terms_.end(), {d(s), d(s - w), d(s - j * w), d(s - (j + 1) * w)});
            if (terms_.size() / 4 > begin)
                add_lag({levels_[l].first_lag + j - p / m, true, 1.0 / (window * window)},
                        {begin, terms_.size() / 4 - begin, 0});
        }
    }
    const std::size_t lag_count = sums_.lags();
    const std::size_t block_start = static_cast<std::size_t>(block) * lag_count;
    for (std::size_t k = 0; k < lags_.size(); ++k)
        sums_.origins[block_start + lags_[k].index] += static_cast<std::int64_t>(runs_[k].count);
    // Tile by tile, in groups of lags of one kind (the level-0 lags come first); each tile's sums
    // are added in tile order.
    const kernels::Kernels& sum = kernels::correlator_kernels();
    tile_sums_.resize(12 * lags_.size());
    for (std::size_t begin = 0; begin < stride_; begin += tile) {
        const std::size_t stop = std::min(stride_, begin + tile);
        std::fill(tile_sums_.begin(), tile_sums_.end(), 0.0);
        for (std::size_t g = 0; g < lags_.size();) {
            const bool windowed = lags_[g].windowed;
            std::size_t n = 1;
            while (n < kernels::group && g + n < lags_.size() && lags_[g + n].windowed == windowed) ++n;
            if (windowed)
                sum.windowed(terms_.data(), &runs_[g], n, stride_, begin, stop, &tile_sums_[12 * g]);
            else
                sum.sampled(columns_.data(), &runs_[g], n, stride_, begin, stop, &tile_sums_[12 * g]);
            g += n;
        }
        for (std::size_t k = 0; k < lags_.size(); ++k) {
            const std::size_t at_lag = block_start + lags_[k].index;
            for (int c = 0; c < 9; ++c) sums_.vacf[9 * at_lag + c] += tile_sums_[12 * k + c] * lags_[k].scale;
            for (int c = 0; c < 3; ++c) sums_.msd[3 * at_lag + c] += tile_sums_[12 * k + 9 + c];
        }
    }
}

const CorrelationSums& Correlator::finish() {
    sum_batch();
    wait_for_sums();
    return sums_;
}

std::size_t Correlator::stored_bytes() const {
    std::size_t floats = velocity_.size() + origin_.size();
    for (const Level& level : levels_) floats += level.values.size();
    return floats * sizeof(float) + reference_.size() * sizeof(Vec3);
}

template <typename Archive, typename Self>
void Correlator::transfer(Archive& archive, Self& s) {
    archive.io(s.samples_);
    archive.io(s.summed_);
    archive.io(s.batch_block_);
    archive.io(s.reference_);
    archive.io(s.velocity_);
    for (auto& level : s.levels_) archive.io(level.values);  // a level not yet reached is empty
    CorrelationSums::transfer(archive, s.sums_);
}

void Correlator::save(StateWriter& out) const {
    wait_for_sums();
    transfer(out, *this);
}

void Correlator::restore(StateReader& in) {
    wait_for_sums();
    const std::size_t velocity_size = velocity_.size();
    const CorrelationSums shape = sums_;
    transfer(in, *this);
    bool fits = velocity_.size() == velocity_size && sums_.lag_steps == shape.lag_steps && sums_.blocks == shape.blocks &&
                sums_.vacf.size() == shape.vacf.size() && sums_.msd.size() == shape.msd.size() &&
                sums_.origins.size() == shape.origins.size() && samples_ >= summed_ && samples_ - summed_ < shape_.batch &&
                batch_block_ >= 0 && batch_block_ < shape.blocks &&
                (reference_.empty() ? samples_ == 0 : reference_.size() == static_cast<std::size_t>(particles_));
    for (const Level& level : levels_)
        fits = fits && (level.values.empty() || level.values.size() == static_cast<std::size_t>(level.slots) * 3 * stride_);
    // The background's rings keep one batch more: a run resumes with the --threads it started with.
    if (!fits)
        throw CheckpointError("checkpoint: the correlator does not match the config's, or the run was started with "
                              "another --threads");
}

}  // namespace edmd
