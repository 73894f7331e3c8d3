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

constexpr std::size_t lanes = 16;
// Spheres summed together: a tile's rings (a few tens of kB at the paper's shape) stay in the
// first- and second-level caches while every lag of the batch passes over them.
constexpr std::size_t tile = 256;

// Sixteen lanes of single precision as one value (GCC's vector extension): the operations are
// lane by lane, so AVX-512 does one instruction where SSE does four, with the same bits.
typedef float Lanes __attribute__((vector_size(lanes * sizeof(float))));

// Sixteen floats from a column (64-byte aligned: the columns are whole lanes of a 64-byte aligned
// array). A macro, not a function: a function returning a 64-byte vector has an ABI that depends on
// the target, which GCC warns about for the baseline clone.
#define LOAD_LANES(column, at) (*reinterpret_cast<const Lanes*>((column) + (at)))

typedef double HalfLanes __attribute__((vector_size(lanes / 2 * sizeof(double))));
typedef double Quarter __attribute__((vector_size(lanes / 4 * sizeof(double))));
typedef double Eighth __attribute__((vector_size(lanes / 8 * sizeof(double))));

// Adds the double sum of the 16 lanes of each of the 12 partial sums to out, in a fixed tree
// (lane l with l + 8, then with l + 4, l + 2, l + 1).
void add_lanes(const Lanes (&partial)[12], double* out) {
    for (int c = 0; c < 12; ++c) {
        typedef float Half __attribute__((vector_size(lanes / 2 * sizeof(float))));
        Half low, high;
        __builtin_memcpy(&low, &partial[c], sizeof low);
        __builtin_memcpy(&high, reinterpret_cast<const char*>(&partial[c]) + sizeof low, sizeof high);
        const HalfLanes eight = __builtin_convertvector(low, HalfLanes) + __builtin_convertvector(high, HalfLanes);
        const Quarter four = Quarter{eight[0], eight[1], eight[2], eight[3]} + Quarter{eight[4], eight[5], eight[6], eight[7]};
        const Eighth two = Eighth{four[0], four[1]} + Eighth{four[2], four[3]};
        out[c] += two[0] + two[1];
    }
}

// The nine products a_a b_b and the three squares of d into the partial sums.
inline void add_term(Lanes (&partial)[12], const Lanes (&a)[3], const Lanes (&b)[3], const Lanes (&d)[3]) {
    for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q) partial[3 * p + q] += a[p] * b[q];
    for (int c = 0; c < 3; ++c) partial[9 + c] += d[c] * d[c];
}

// Level 0, lag j: for each sample s of the batch, now[t] points at the columns of s (Δu, then D,
// each three columns `stride` apart) and now[t − j] at those of s − j; the sums are Δu_a(s) Δu_b(s − j) and (D(s) − D(s − j))². Compiled for
// AVX-512, AVX2 and the baseline and picked at load time; no product is fused into an addition
// (-ffp-contract=off), so all three give the same bits.
__attribute__((target_clones("avx512f", "avx2", "default")))
void sum_sampled(const Columns* now, std::size_t count, std::size_t lag, std::size_t stride, std::size_t begin,
                 std::size_t end, double* out) {
    Lanes partial[12] = {};
    for (std::size_t t = 0; t < count; ++t) {
        const float* const u = now[t][0];
        const float* const d = now[t][1];
        const float* const older_u = (&now[t] - lag)[0][0];
        const float* const older_d = (&now[t] - lag)[0][1];
        for (std::size_t i = begin; i < end; i += lanes) {
            Lanes a[3], b[3], dd[3];
            for (int c = 0; c < 3; ++c) {
                a[c] = LOAD_LANES(u + c * stride, i);
                b[c] = LOAD_LANES(older_u + c * stride, i);
                dd[c] = LOAD_LANES(d + c * stride, i) - LOAD_LANES(older_d + c * stride, i);
            }
            add_term(partial, a, b, dd);
        }
    }
    add_lanes(partial, out);
}

// Level l > 0, window W = m^l samples: terms point at the D columns of (s, s − W, s − jW,
// s − (j + 1)W), each three columns `stride` apart, and give the
// window displacements a = D(s) − D(s − W), b = D(s − jW) − D(s − (j + 1)W), their products a_a b_b
// (W²δ² times the product of the window-averaged Δu) and (D(s) − D(s − jW))².
__attribute__((target_clones("avx512f", "avx2", "default")))
void sum_windowed(const Term* terms, std::size_t count, std::size_t stride, std::size_t begin, std::size_t end,
                  double* out) {
    Lanes partial[12] = {};
    for (std::size_t t = 0; t < count; ++t) {
        const Term p = terms[t];
        for (std::size_t i = begin; i < end; i += lanes) {
            Lanes a[3], b[3], d[3];
            for (int c = 0; c < 3; ++c) {
                const Lanes now = LOAD_LANES(p[0] + c * stride, i), then = LOAD_LANES(p[2] + c * stride, i);
                a[c] = now - LOAD_LANES(p[1] + c * stride, i);
                b[c] = then - LOAD_LANES(p[3] + c * stride, i);
                d[c] = now - then;
            }
            add_term(partial, a, b, d);
        }
    }
    add_lanes(partial, out);
}

}  // namespace

Correlator::Correlator(int particles, const CorrelatorShape& shape, int blocks)
    : particles_(particles), stride_((static_cast<std::size_t>(std::max(particles, 1)) + lanes - 1) / lanes * lanes),
      shape_(shape) {
    const int p = shape.points, m = shape.averaging;
    if (particles < 1 || shape.levels < 1 || p < 2 || shape.batch < 1 || blocks < 1 || !(shape.interval > 0.0))
        throw std::invalid_argument("Correlator: need particles, levels, batch and blocks >= 1, points >= 2 and a "
                                    "positive interval");
    if (shape.levels > 1 && (m < 2 || p < 2 * m || p % m != 0))
        throw std::invalid_argument("Correlator: need averaging >= 2 and points a multiple of averaging, at least "
                                    "twice it");
    const int top = shape.levels - 1;
    std::int64_t scale = 1;
    for (int l = 0; l < shape.levels; ++l) {
        Level level;
        level.scale = scale;
        level.first_lag = static_cast<int>(sums_.lag_steps.size());
        for (int j = l == 0 ? 0 : p / m; j < p; ++j) sums_.lag_steps.push_back(j * scale);
        // The values it may still need: the multiples of m^l from p m^l before the batch's first
        // sample to its last, less those that belong to the levels above (every m-th).
        const std::int64_t multiples = p + 1 + (shape.batch - 1) / scale;
        level.slots = static_cast<int>(l == top ? multiples : multiples - multiples / m);
        levels_.push_back(std::move(level));
        if (l < top && scale > (std::int64_t{1} << 50) / m)
            throw std::invalid_argument("Correlator: the longest lag overflows (fewer levels)");
        scale *= m;
    }
    velocity_slots_ = p - 1 + shape.batch;
    velocity_.assign(static_cast<std::size_t>(velocity_slots_) * 3 * stride_, 0.0f);
    origin_.assign(3 * stride_, 0.0f);
    sums_.resize(blocks);
}

Correlator Correlator::exact(int particles, int lags, int blocks, double interval) {
    CorrelatorShape shape;
    shape.levels = 1;
    shape.points = lags;
    shape.interval = interval;
    return Correlator(particles, shape, blocks);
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
void Correlator::sum_batch() {
    const std::int64_t first = summed_, end = samples_;
    summed_ = samples_;
    if (first == end) return;
    const int p = shape_.points, m = shape_.averaging;
    terms_.clear();
    lags_.clear();
    // The level-0 columns of every sample the batch reaches back to, looked up once.
    const std::int64_t oldest = std::max<std::int64_t>(0, first - (p - 1));
    columns_.clear();
    for (std::int64_t s = oldest; s < end; ++s) columns_.push_back({velocity(s), displacement(s)});
    for (int j = 0; j < p; ++j) {
        const std::int64_t from = std::max<std::int64_t>(first, j);
        if (from < end)
            lags_.push_back({j, false, 1.0, static_cast<std::size_t>(from - oldest), static_cast<std::size_t>(end - from)});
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
            const std::size_t begin = terms_.size();
            for (std::int64_t s = std::max(on_grid, (j + 1) * w); s < end; s += w)
                terms_.push_back({d(s), d(s - w), d(s - j * w), d(s - (j + 1) * w)});
            if (terms_.size() > begin)
                lags_.push_back({levels_[l].first_lag + j - p / m, true, 1.0 / (window * window), begin,
                                 terms_.size() - begin});
        }
    }
    const std::size_t lag_count = sums_.lags();
    const std::size_t block_start = static_cast<std::size_t>(batch_block_) * lag_count;
    for (const LagTerms& lag : lags_) sums_.origins[block_start + lag.index] += static_cast<std::int64_t>(lag.count);
    // Tile by tile, so that the tile's columns stay in cache across the lags; each tile's sums
    // are added in tile order.
    for (std::size_t begin = 0; begin < stride_; begin += tile) {
        const std::size_t stop = std::min(stride_, begin + tile);
        for (const LagTerms& lag : lags_) {
            double sum[12] = {};
            if (lag.windowed)
                sum_windowed(&terms_[lag.first], lag.count, stride_, begin, stop, sum);
            else
                sum_sampled(&columns_[lag.first], lag.count, static_cast<std::size_t>(lag.index), stride_, begin, stop,
                            sum);
            const std::size_t at_lag = block_start + lag.index;
            for (int c = 0; c < 9; ++c) sums_.vacf[9 * at_lag + c] += sum[c] * lag.scale;
            for (int c = 0; c < 3; ++c) sums_.msd[3 * at_lag + c] += sum[9 + c];
        }
    }
}

const CorrelationSums& Correlator::finish() {
    sum_batch();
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

void Correlator::save(StateWriter& out) const { transfer(out, *this); }

void Correlator::restore(StateReader& in) {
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
    if (!fits) throw CheckpointError("checkpoint: the correlator does not match the config's");
}

}  // namespace edmd
