#include "track_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>

#include "camera_noise.hpp"
#include "input_error.hpp"
#include "order.hpp"

namespace analysis {

namespace {

// One row of a track table, with its distance s from the rough wall.
struct Point {
    std::int64_t frame;
    double s, x, y, z, vx, vy, vz;
};

// Sums kept per block of origin frames, `width` numbers a block, for delete-one-block jackknife
// errors (the blocks of a table are consecutive stretches of its frames; tables pool block by block).
struct BlockSums {
    int blocks;
    std::size_t width;
    std::vector<double> sums;
    BlockSums(int block_count, std::size_t numbers) : blocks(block_count), width(numbers), sums(block_count * numbers, 0.0) {}
    double* of(int block) { return &sums[static_cast<std::size_t>(block) * width]; }
    std::vector<double> total(int left_out = -1) const {
        std::vector<double> out(width, 0.0);
        for (int b = 0; b < blocks; ++b)
            if (b != left_out)
                for (std::size_t k = 0; k < width; ++k) out[k] += sums[b * width + k];
        return out;
    }
};

// Estimates from pooled sums, with their delete-one-block jackknife errors: `estimate` maps the
// sums (all blocks, or all but one) to the numbers reported.
struct Estimates {
    std::vector<double> value, error;
};
Estimates jackknife(const BlockSums& s, const std::function<std::vector<double>(const std::vector<double>&)>& estimate) {
    Estimates out;
    out.value = estimate(s.total());
    std::vector<std::vector<double>> replicates;
    for (int b = 0; b < s.blocks; ++b) replicates.push_back(estimate(s.total(b)));
    out.error.assign(out.value.size(), 0.0);
    for (std::size_t k = 0; k < out.value.size(); ++k) {
        double mean = 0.0;
        for (const auto& r : replicates) mean += r[k] / s.blocks;
        double spread = 0.0;
        for (const auto& r : replicates) spread += (r[k] - mean) * (r[k] - mean);
        out.error[k] = std::sqrt((s.blocks - 1.0) / s.blocks * spread);
    }
    return out;
}

double ratio(double numerator, double count) { return count > 0.0 ? numerator / count : std::nan(""); }

// A table's rows grouped by particle, each particle's points in frame order, and its frame range.
struct Tracks {
    std::vector<std::vector<Point>> particles;
    std::vector<std::int64_t> frames;  // the frame numbers present (a missing one is a gap)
    std::int64_t first_frame = 0, last_frame = 0;
    double frame_interval = 0.0;
    bool has_velocity = false;
    int block_of(std::int64_t frame, int blocks) const {
        return static_cast<int>((frame - first_frame) * blocks / (last_frame - first_frame + 1));
    }
};

Tracks tracks_of(const TrackTable& t, const TrackOptions& o) {
    Tracks out;
    out.first_frame = t.frame.front();
    out.last_frame = t.frame.back();
    out.frame_interval = t.frame_interval;
    out.has_velocity = t.has_velocity;
    for (std::size_t r = 0; r < t.size(); ++r)
        if (r == 0 || t.frame[r] != t.frame[r - 1]) out.frames.push_back(t.frame[r]);
    std::vector<std::size_t> order(t.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return t.particle[a] < t.particle[b]; });
    for (std::size_t k = 0; k < order.size(); ++k) {
        const std::size_t r = order[k];
        if (k == 0 || t.particle[r] != t.particle[order[k - 1]]) out.particles.emplace_back();
        out.particles.back().push_back({t.frame[r], o.direction * (t.y[r] - o.wall), t.x[r], t.y[r], t.z[r],
                                        t.has_velocity ? t.vx[r] : 0.0, t.has_velocity ? t.vy[r] : 0.0,
                                        t.has_velocity ? t.vz[r] : 0.0});
    }
    return out;
}

int layer_of(double s, const TrackOptions& o) {
    if (!(s >= 0.0)) return -1;
    const double k = std::floor(s / o.layer_width);
    return k < o.layers ? static_cast<int>(k) : -1;
}

// Calls visit(points, first, count) for every stretch of consecutive frames in which a particle's
// centre stays inside layer k: what the experiment tracks as one particle of that layer.
template <typename Visit>
void for_each_stretch(const std::vector<Tracks>& all, int k, const TrackOptions& o, Visit visit) {
    for (const Tracks& tracks : all)
        for (const auto& points : tracks.particles) {
            std::size_t begin = 0;
            while (begin < points.size()) {
                if (layer_of(points[begin].s, o) != k) {
                    ++begin;
                    continue;
                }
                std::size_t end = begin + 1;
                while (end < points.size() && points[end].frame == points[end - 1].frame + 1 && layer_of(points[end].s, o) == k)
                    ++end;
                visit(tracks, points, begin, end - begin);
                begin = end;
            }
        }
}

// The largest distance from the rough wall of any centre: how far the profiles reach.
double farthest(const std::vector<Tracks>& all) {
    double s_max = 0.0;
    for (const Tracks& tracks : all)
        for (const auto& points : tracks.particles)
            for (const Point& p : points) s_max = std::max(s_max, p.s);
    return s_max;
}

// One-frame displacement velocities, binned by the midpoint's s: the mean velocity profile.
struct Profile {
    Table table;
    std::vector<double> mean_flow, strain_rate;  // per layer: <v_x> and the slope of v_x against s inside it
};

Profile velocity_profile(const std::vector<Tracks>& all, const TrackOptions& o, const std::string& command) {
    const double s_max = farthest(all);
    const std::size_t bins = static_cast<std::size_t>(std::floor(s_max / o.profile_bin)) + 1;
    // Per bin: count, vx, vy, vz; then per layer: count, s, s^2, vx, s vx.
    BlockSums sums(o.blocks, 4 * bins + 5 * static_cast<std::size_t>(o.layers));
    for (const Tracks& tracks : all)
        for (const auto& points : tracks.particles)
            for (std::size_t a = 0; a + 1 < points.size(); ++a) {
                const Point &p = points[a], &q = points[a + 1];
                if (q.frame != p.frame + 1) continue;
                const double s = 0.5 * (p.s + q.s);
                if (s < 0.0) continue;
                const double dt = tracks.frame_interval;
                const double vx = (q.x - p.x) / dt, vy = (q.y - p.y) / dt, vz = (q.z - p.z) / dt;
                double* block = sums.of(tracks.block_of(p.frame, o.blocks));
                double* bin = block + 4 * static_cast<std::size_t>(std::floor(s / o.profile_bin));
                bin[0] += 1.0, bin[1] += vx, bin[2] += vy, bin[3] += vz;
                if (const int k = layer_of(s, o); k >= 0) {
                    double* layer = block + 4 * bins + 5 * static_cast<std::size_t>(k);
                    layer[0] += 1.0, layer[1] += s, layer[2] += s * s, layer[3] += vx, layer[4] += s * vx;
                }
            }
    const Estimates e = jackknife(sums, [&](const std::vector<double>& t) {
        std::vector<double> out;
        for (std::size_t b = 0; b < bins; ++b)
            for (int c = 1; c <= 3; ++c) out.push_back(ratio(t[4 * b + c], t[4 * b]));
        for (int k = 0; k < o.layers; ++k) {
            const double* l = &t[4 * bins + 5 * static_cast<std::size_t>(k)];
            out.push_back(ratio(l[3], l[0]));
            out.push_back((l[0] * l[4] - l[1] * l[3]) / (l[0] * l[2] - l[1] * l[1]));
        }
        return out;
    });
    const std::vector<double> counts = sums.total();
    Profile out;
    Table& table = out.table;
    table.notes = {command,
                   "the mean velocity across the channel: one-frame displacement velocities binned by the midpoint's "
                   "distance s from the rough wall; _err delete-one-block jackknife over blocks of frames; "
                   "strain_rate = d<v_x>/ds by central differences between bins"};
    table.columns = {{"s", "d"},      {"samples", "1"}, {"vx", "d/time"},         {"vx_err", "d/time"},
                     {"vy", "d/time"}, {"vz", "d/time"}, {"strain_rate", "1/time"}};
    for (std::size_t b = 0; b < bins; ++b) {
        auto vx_at = [&](std::size_t bin) { return e.value[3 * bin]; };
        const double slope = b > 0 && b + 1 < bins ? (vx_at(b + 1) - vx_at(b - 1)) / (2 * o.profile_bin) : std::nan("");
        table.rows.push_back({(b + 0.5) * o.profile_bin, counts[4 * b], e.value[3 * b], e.error[3 * b], e.value[3 * b + 1],
                              e.value[3 * b + 2], slope});
    }
    for (int k = 0; k < o.layers; ++k) {
        out.mean_flow.push_back(e.value[3 * bins + 2 * static_cast<std::size_t>(k)]);
        out.strain_rate.push_back(e.value[3 * bins + 2 * static_cast<std::size_t>(k) + 1]);
    }
    return out;
}

// Spheres per frame and per d of s, in bins of density_bin: the layering near the rough wall.
Table number_density(const std::vector<Tracks>& all, const TrackOptions& o, const std::string& command,
                     std::vector<double>& peak_of_layer) {
    const double s_max = farthest(all);
    const std::size_t bins = static_cast<std::size_t>(std::floor(s_max / o.density_bin)) + 1;
    BlockSums sums(o.blocks, bins + 1);  // the counts, then the frames of the block
    for (const Tracks& tracks : all) {
        for (const std::int64_t f : tracks.frames) sums.of(tracks.block_of(f, o.blocks))[bins] += 1.0;
        for (const auto& points : tracks.particles)
            for (const Point& p : points)
                if (p.s >= 0.0) sums.of(tracks.block_of(p.frame, o.blocks))[static_cast<std::size_t>(std::floor(p.s / o.density_bin))] += 1.0;
    }
    const Estimates e = jackknife(sums, [&](const std::vector<double>& t) {
        std::vector<double> out(bins);
        for (std::size_t b = 0; b < bins; ++b) out[b] = t[b] / (t[bins] * o.density_bin);
        return out;
    });
    Table table;
    table.notes = {command, "the number density across the channel: spheres per frame and per d of s (the distance from "
                            "the rough wall), in bins of " + format_number(o.density_bin) + " d; _err delete-one-block jackknife"};
    table.columns = {{"s", "d"}, {"density", "1/d"}, {"density_err", "1/d"}};
    for (std::size_t b = 0; b < bins; ++b) table.rows.push_back({(b + 0.5) * o.density_bin, e.value[b], e.error[b]});
    // Each layer's density peak: its highest bin (the first of equals), refined to the vertex of the
    // parabola through that bin and its two neighbours.
    peak_of_layer.assign(o.layers, std::nan(""));
    for (int k = 0; k < o.layers; ++k) {
        std::size_t best = bins;
        for (std::size_t b = 1; b + 1 < bins; ++b)
            if (layer_of((b + 0.5) * o.density_bin, o) == k && (best == bins || e.value[b] > e.value[best])) best = b;
        if (best == bins || !(e.value[best] > 0.0)) continue;
        const double left = e.value[best - 1], middle = e.value[best], right = e.value[best + 1];
        const double curvature = left - 2.0 * middle + right;
        // Only a true local maximum is refined (a peak at the layer's edge, the density still rising
        // into the next layer, stays at its bin); the vertex then lies within half a bin.
        const double shift = curvature < 0.0 && middle >= left && middle >= right ? 0.5 * (left - right) / curvature : 0.0;
        peak_of_layer[k] = (best + 0.5 + shift) * o.density_bin;
    }
    return table;
}

// The first strain at which a decaying correlation falls below 1/e (linear between lags), and its
// least value over the lags after the first.
double decay_strain(const std::vector<double>& strain, const std::vector<double>& psi) {
    for (std::size_t j = 1; j < psi.size(); ++j)
        if (psi[j] < std::exp(-1.0))
            return strain[j - 1] + (std::exp(-1.0) - psi[j - 1]) * (strain[j] - strain[j - 1]) / (psi[j] - psi[j - 1]);
    return std::nan("");
}
double least_after_first(const std::vector<double>& psi) {
    double least = std::nan("");
    for (std::size_t j = 1; j < psi.size(); ++j)
        if (std::isfinite(psi[j]) && !(psi[j] >= least)) least = psi[j];
    return least;
}

struct LayerResult {
    Table psi, msd;
    int frames_per_velocity = 1;
    double samples = 0.0;
    std::vector<double> bias, bias_error;  // decay strain, decay time, least psi: by displacement, then true
};

// ψ and the MSD of layer k. Per lag j the sums are: pairs, then Δu_a(t) Δu_a(t + j) for a = x, y, z by
// displacement, then by the true velocity; and the MSD's pairs and squares.
LayerResult layer_tables(const std::vector<Tracks>& all, int k, const TrackOptions& o, double mean_flow, double strain_rate,
                         const std::string& command) {
    LayerResult out;
    const double dt = all.front().frame_interval;
    const bool truth = std::all_of(all.begin(), all.end(), [](const Tracks& t) { return t.has_velocity; });
    // No mean flow (or an unknown one): the longest interval the lags allow.
    double frames = std::fabs(mean_flow) > 0.0 ? o.travel / std::fabs(mean_flow) / dt : static_cast<double>(o.max_lag);
    if (o.velocity_frames > 0) frames = o.velocity_frames;
    out.frames_per_velocity = static_cast<int>(std::llround(std::clamp(frames, 1.0, static_cast<double>(o.max_lag))));
    const int n = out.frames_per_velocity;
    const std::size_t lags = static_cast<std::size_t>(o.max_lag) + 1;
    // The mean of each layer's velocities (both kinds), over every point that has a displacement velocity.
    double mean[7] = {};
    for_each_stretch(all, k, o, [&](const Tracks&, const std::vector<Point>& p, std::size_t first, std::size_t count) {
        for (std::size_t a = first; a + n < first + count; ++a) {
            mean[0] += 1.0;
            mean[1] += (p[a + n].x - p[a].x) / (n * dt), mean[2] += (p[a + n].y - p[a].y) / (n * dt), mean[3] += (p[a + n].z - p[a].z) / (n * dt);
            mean[4] += p[a].vx, mean[5] += p[a].vy, mean[6] += p[a].vz;
        }
    });
    out.samples = mean[0];
    for (int c = 1; c < 7; ++c) mean[c] = ratio(mean[c], mean[0]);
    BlockSums psi_sums(o.blocks, 7 * lags), msd_sums(o.blocks, 4 * lags);
    for_each_stretch(all, k, o, [&](const Tracks& tracks, const std::vector<Point>& p, std::size_t first, std::size_t count) {
        auto fluctuation = [&](std::size_t a, double (&u)[6]) {
            u[0] = (p[a + n].x - p[a].x) / (n * dt) - mean[1];
            u[1] = (p[a + n].y - p[a].y) / (n * dt) - mean[2];
            u[2] = (p[a + n].z - p[a].z) / (n * dt) - mean[3];
            u[3] = p[a].vx - mean[4], u[4] = p[a].vy - mean[5], u[5] = p[a].vz - mean[6];
        };
        for (std::size_t a = first; a < first + count; ++a) {
            double* psi_block = psi_sums.of(tracks.block_of(p[a].frame, o.blocks));
            double* msd_block = msd_sums.of(tracks.block_of(p[a].frame, o.blocks));
            double u0[6], u1[6];
            const bool has_velocity = a + n < first + count;
            if (has_velocity) fluctuation(a, u0);
            for (std::size_t j = 0; j < lags && a + j < first + count; ++j) {
                const Point &from = p[a], &to = p[a + j];
                double* m = msd_block + 4 * j;
                const double dx = to.x - from.x - mean_flow * j * dt;  // affine-free: less the layer's mean flow
                m[0] += 1.0, m[1] += dx * dx, m[2] += (to.y - from.y) * (to.y - from.y), m[3] += (to.z - from.z) * (to.z - from.z);
                if (!has_velocity || a + j + n >= first + count) continue;
                fluctuation(a + j, u1);
                double* s = psi_block + 7 * j;
                s[0] += 1.0;
                for (int c = 0; c < 6; ++c) s[1 + c] += u0[c] * u1[c];
            }
        }
    });
    // The lags with pairs in every block's total.
    const std::vector<double> psi_total = psi_sums.total(), msd_total = msd_sums.total();
    std::size_t psi_lags = 0, msd_lags = 0;
    while (psi_lags < lags && psi_total[7 * psi_lags] > 0.0) ++psi_lags;
    while (msd_lags < lags && msd_total[4 * msd_lags] > 0.0) ++msd_lags;
    // The layer's strain; nan where it has no shear (a uniform flow), whose decay is in time alone.
    const double gamma = std::fabs(strain_rate) > 0.0 ? std::fabs(strain_rate) : std::nan("");
    std::vector<double> strain(psi_lags), lag_time(psi_lags);
    for (std::size_t j = 0; j < psi_lags; ++j) strain[j] = gamma * j * dt, lag_time[j] = j * dt;
    // ψ_aa(j) = c_aa(j) / c_aa(0), c the mean product; ψ averaged over x and z pools both components.
    auto psi_of = [&](const std::vector<double>& t) {
        std::vector<double> out;
        for (int kind = 0; kind < (truth ? 2 : 1); ++kind) {
            const int at = 1 + 3 * kind;
            auto c = [&](std::size_t j, int a) { return ratio(t[7 * j + at + a], t[7 * j]); };
            for (std::size_t j = 0; j < psi_lags; ++j) {
                for (int a = 0; a < 3; ++a) out.push_back(c(j, a) / c(0, a));
                out.push_back((c(j, 0) + c(j, 2)) / (c(0, 0) + c(0, 2)));
            }
        }
        // The bias measures of ψ averaged over x and z: decay strain and least value, by kind.
        for (int kind = 0; kind < (truth ? 2 : 1); ++kind) {
            std::vector<double> psi_xz(psi_lags);
            for (std::size_t j = 0; j < psi_lags; ++j) psi_xz[j] = out[kind * 4 * psi_lags + 4 * j + 3];
            out.push_back(decay_strain(strain, psi_xz));
            out.push_back(decay_strain(lag_time, psi_xz));
            out.push_back(least_after_first(psi_xz));
        }
        return out;
    };
    const Estimates psi = psi_lags > 0 ? jackknife(psi_sums, psi_of) : Estimates{};
    Table& table = out.psi;
    table.notes = {command,
                   "psi per layer as the experiment measures it: velocities from displacements over " + std::to_string(n) +
                       " frames (the time in which the layer's mean flow moves " + format_number(o.travel) +
                       " d), less the layer's mean; a particle counts only while its centre stays in the layer; "
                       "psi_xz = (c_xx + c_zz) / (c_xx(0) + c_zz(0)), the average over x and z" +
                       (truth ? "; true_: the same from the table's true velocities, over the same pairs" : "") +
                       "; strain = |strain_rate| t, the layer's own; _err delete-one-block jackknife"};
    table.columns = {{"t", "time"}, {"strain", "1"}, {"pairs", "1"}};
    const char* names[] = {"psi_xx", "psi_yy", "psi_zz", "psi_xz"};
    for (int kind = 0; kind < (truth ? 2 : 1); ++kind)
        for (const char* name : names) {
            const std::string full = (kind ? "true_" : "") + std::string(name);
            table.columns.push_back({full, "1"});
            table.columns.push_back({full + "_err", "1"});
        }
    for (std::size_t j = 0; j < psi_lags; ++j) {
        std::vector<double> row = {j * dt, strain[j], psi_total[7 * j]};
        for (int kind = 0; kind < (truth ? 2 : 1); ++kind)
            for (int c = 0; c < 4; ++c) {
                const std::size_t at = kind * 4 * psi_lags + 4 * j + c;
                row.push_back(psi.value[at]);
                row.push_back(psi.error[at]);
            }
        table.rows.push_back(row);
    }
    const std::size_t bias_at = (truth ? 2 : 1) * 4 * psi_lags;
    for (int m = 0; m < 6; ++m) {
        const bool present = psi_lags > 0 && bias_at + m < psi.value.size();
        out.bias.push_back(present ? psi.value[bias_at + m] : std::nan(""));
        out.bias_error.push_back(present ? psi.error[bias_at + m] : std::nan(""));
    }
    const Estimates msd = msd_lags > 0 ? jackknife(msd_sums, [&](const std::vector<double>& t) {
        std::vector<double> values;
        for (std::size_t j = 0; j < msd_lags; ++j)
            for (int a = 1; a <= 3; ++a) values.push_back(ratio(t[4 * j + a], t[4 * j]));
        return values;
    }) : Estimates{};
    out.msd.notes = {command, "the mean squared displacement per direction in the layer, a particle counted only while "
                              "its centre stays in it; msd_x affine-free (less the layer's mean flow times t); _err "
                              "delete-one-block jackknife"};
    out.msd.columns = {{"t", "time"}, {"strain", "1"}, {"pairs", "1"}, {"msd_x", "d^2"}, {"msd_x_err", "d^2"},
                       {"msd_y", "d^2"}, {"msd_y_err", "d^2"}, {"msd_z", "d^2"}, {"msd_z_err", "d^2"}};
    for (std::size_t j = 0; j < msd_lags; ++j)
        out.msd.rows.push_back({j * dt, gamma * j * dt, msd_total[4 * j], msd.value[3 * j], msd.error[3 * j],
                                msd.value[3 * j + 1], msd.error[3 * j + 1], msd.value[3 * j + 2], msd.error[3 * j + 2]});
    return out;
}

// The spheres of a point set away from its open edges: at least `edge` from the bounding
// rectangle of (u, v) along each direction marked open. Their Delaunay bonds are those of the
// full plane (in a dense layer a sphere's neighbours lie within about 1.5 d).
std::vector<char> away_from_edges(const std::vector<double>& u, const std::vector<double>& v, bool open_u, bool open_v,
                                  double edge = 2.0) {
    const auto [u_lo, u_hi] = std::minmax_element(u.begin(), u.end());
    const auto [v_lo, v_hi] = std::minmax_element(v.begin(), v.end());
    std::vector<char> inside(u.size());
    for (std::size_t k = 0; k < u.size(); ++k)
        inside[k] = (!open_u || (u[k] - *u_lo >= edge && *u_hi - u[k] >= edge)) &&
                    (!open_v || (v[k] - *v_lo >= edge && *v_hi - v[k] >= edge));
    return inside;
}

// Calls visit(block, rows begin..end) for every q6_every-th frame of every table.
template <typename Visit>
void for_each_order_frame(const std::vector<TrackTable>& tables, const TrackOptions& o, Visit&& visit) {
    for (const TrackTable& t : tables) {
        const std::int64_t first = t.frame.front(), last = t.frame.back();
        for (std::size_t begin = 0; begin < t.size();) {
            std::size_t end = begin;
            while (end < t.size() && t.frame[end] == t.frame[begin]) ++end;
            if ((t.frame[begin] - first) % o.q6_every == 0)
                visit(t, static_cast<int>((t.frame[begin] - first) * o.blocks / (last - first + 1)), begin, end);
            begin = end;
        }
    }
}

// Per layer: frames (or slabs) averaged, q6, psi6^2; jackknifed over blocks of frames.
Estimates order_estimates(const BlockSums& sums, const TrackOptions& o) {
    return jackknife(sums, [&](const std::vector<double>& s) {
        std::vector<double> out;
        for (int k = 0; k < o.layers; ++k) {
            out.push_back(ratio(s[3 * k + 1], s[3 * k]));
            out.push_back(ratio(s[3 * k + 2], s[3 * k]));
        }
        return out;
    });
}

void add_order(BlockSums& sums, int block, int k, const PlanarOrder& order) {
    if (!std::isfinite(order.q6)) return;
    double* s = sums.of(block) + 3 * static_cast<std::size_t>(k);
    s[0] += 1.0, s[1] += order.q6, s[2] += order.psi6_squared;
}

// The paper's planar q6 of each layer in the vorticity plane: its centres projected on x-z and
// bonded by the Delaunay triangulation, periodic of length o.box (a simulation's), or open (a
// camera's window: only the bonds of spheres 2 d inside the layer's extent count), averaged over
// every q6_every-th frame; with psi6_squared, its estimate free of the 1/sqrt(bonds) noise floor.
Estimates vorticity_plane_order(const std::vector<TrackTable>& tables, const TrackOptions& o) {
    BlockSums sums(o.blocks, 3 * static_cast<std::size_t>(o.layers));  // per layer: frames, q6, psi6^2
    const bool periodic = o.box > 0.0;
    for_each_order_frame(tables, o, [&](const TrackTable& t, int block, std::size_t begin, std::size_t end) {
        std::vector<std::vector<double>> u(o.layers), v(o.layers);
        for (std::size_t r = begin; r < end; ++r) {
            const int k = layer_of(o.direction * (t.y[r] - o.wall), o);
            if (k < 0) continue;
            u[k].push_back(periodic ? t.x[r] - o.box * std::floor(t.x[r] / o.box) : t.x[r]);
            v[k].push_back(periodic ? t.z[r] - o.box * std::floor(t.z[r] / o.box) : t.z[r]);
        }
        for (int k = 0; k < o.layers; ++k) {
            if (u[k].size() < 3) continue;
            try {
                add_order(sums, block, k,
                          periodic ? plane_order(u[k], v[k], o.box, 0.0)
                                   : bond_order_of(strip_delaunay(u[k], v[k], 0.0), away_from_edges(u[k], v[k], true, true)));
            } catch (const InputError&) {
                // Points Qhull cannot triangulate (all on one line): the layer has no planar order here.
            }
        }
    });
    return order_estimates(sums, o);
}

// Bonds of the shear plane longer than this are not counted: the walls leave the triangulation's
// hull along the wall layer, whose edges join spheres that are no neighbours (two spheres by the
// wall with a third between them, higher up); in a dense layer neighbours lie within 1.5 d (the
// first minimum of the planar pair correlation is near 1.4 d).
constexpr double longest_shear_plane_bond = 1.6;

// The same in the shear plane (x-y): slabs of equal thickness, at least 1 d, across z, each
// triangulated across the whole channel (periodic in x with o.box, open in y, where the walls
// are; open in x too without a box); a layer's q6 in a slab from the bonds of its spheres (without
// a box, those 2 d inside the slab's extent in x) no longer than longest_shear_plane_bond,
// averaged over slabs and frames.
Estimates shear_plane_order(const std::vector<TrackTable>& tables, const TrackOptions& o) {
    BlockSums sums(o.blocks, 3 * static_cast<std::size_t>(o.layers));
    const bool periodic = o.box > 0.0;
    for_each_order_frame(tables, o, [&](const TrackTable& t, int block, std::size_t begin, std::size_t end) {
        auto wrapped = [&](double w) { return periodic ? w - o.box * std::floor(w / o.box) : w; };
        double z_low = INFINITY, z_high = -INFINITY;
        for (std::size_t r = begin; r < end; ++r) z_low = std::min(z_low, wrapped(t.z[r])), z_high = std::max(z_high, wrapped(t.z[r]));
        const double span = periodic ? o.box : std::nextafter(z_high - z_low, INFINITY);
        const double thickness = span / std::max(1.0, std::floor(span));
        std::map<long, std::vector<std::size_t>> slabs;
        for (std::size_t r = begin; r < end; ++r)
            slabs[static_cast<long>(std::floor((wrapped(t.z[r]) - z_low) / thickness))].push_back(r);
        for (const auto& [slab, rows] : slabs) {
            if (rows.size() < 3) continue;
            std::vector<double> u, v;
            std::vector<int> layer;
            for (const std::size_t r : rows) {
                u.push_back(wrapped(t.x[r]));
                v.push_back(t.y[r]);
                layer.push_back(layer_of(o.direction * (t.y[r] - o.wall), o));
            }
            std::vector<PlaneBond> bonds;
            try {
                bonds = strip_delaunay(u, v, periodic ? o.box : 0.0);
            } catch (const InputError&) {
                continue;  // points on one line: no bonds to order
            }
            std::erase_if(bonds, [](const PlaneBond& b) { return std::hypot(b.du, b.dv) > longest_shear_plane_bond; });
            const std::vector<char> inside = away_from_edges(u, v, !periodic, false);
            for (int k = 0; k < o.layers; ++k) {
                std::vector<char> counted(u.size());
                for (std::size_t m = 0; m < u.size(); ++m) counted[m] = layer[m] == k && inside[m];
                add_order(sums, block, k, bond_order_of(bonds, counted));
            }
        }
    });
    return order_estimates(sums, o);
}

TrackTables tables_of(const std::vector<Tracks>& all, const std::vector<TrackTable>& tables, const TrackOptions& o,
                      const std::string& command);

}  // namespace

void add_centroid_noise(TrackTable& table, double sigma, std::int64_t seed) {
    for (std::size_t r = 0; r < table.size(); ++r) {
        const int id = static_cast<int>(table.particle[r]);
        table.x[r] += sigma * common::camera_noise(seed, table.frame[r], id, 0);
        table.y[r] += sigma * common::camera_noise(seed, table.frame[r], id, 1);
        table.z[r] += sigma * common::camera_noise(seed, table.frame[r], id, 2);
    }
}

TrackTables track_tables(const std::vector<TrackTable>& tables, const TrackOptions& o, const std::string& command) {
    if (!(o.layer_width > 0.0) || o.layers < 1 || !(o.travel > 0.0) || !(o.profile_bin > 0.0) || !(o.density_bin > 0.0) ||
        o.max_lag < 1 || o.blocks < 2 || (o.direction != 1 && o.direction != -1) || !(o.box >= 0.0) || o.q6_every < 1)
        throw InputError("edstat track: layer width, travel and bins must be positive, layers and max lag at least 1, "
                         "blocks at least 2 and the direction +1 or -1");
    std::vector<Tracks> all;
    for (const TrackTable& t : tables) {
        if (!(t.frame_interval > 0.0)) throw InputError(t.path + ": a single frame: velocities need two");
        if (t.frame.back() - t.frame.front() + 1 < o.blocks)
            throw InputError(t.path + ": " + std::to_string(t.frame.back() - t.frame.front() + 1) + " frames, fewer than the " +
                             std::to_string(o.blocks) + " blocks of the error bars");
        if (std::fabs(t.frame_interval - tables.front().frame_interval) > 1e-9 * tables.front().frame_interval)
            throw InputError(t.path + ": frame interval " + format_number(t.frame_interval) + ", but " + tables.front().path +
                             " has " + format_number(tables.front().frame_interval) + ": pooled tables need one frame rate");
        all.push_back(tracks_of(t, o));
    }
    // The profiles' bins reach the farthest centre, and the lags no farther than the longest table.
    if (const double s_max = farthest(all); s_max > 1e4)
        throw InputError("edstat track: a centre lies " + format_number(s_max) + " d from the rough wall's plane (y = " +
                         format_number(o.wall) + "); at most 10^4 d: check --wall and that lengths are in diameters");
    TrackOptions options = o;
    std::int64_t span = 1;
    for (const TrackTable& t : tables) span = std::max(span, t.frame.back() - t.frame.front());
    options.max_lag = std::min(o.max_lag, span);
    return tables_of(all, tables, options, command);
}

namespace {

TrackTables tables_of(const std::vector<Tracks>& all, const std::vector<TrackTable>& tables, const TrackOptions& o,
                      const std::string& command) {
    TrackTables out;
    const Profile profile = velocity_profile(all, o, command);
    out.profile = profile.table;
    std::vector<double> peaks;
    out.density = number_density(all, o, command, peaks);
    const bool truth = std::all_of(tables.begin(), tables.end(), [](const TrackTable& t) { return t.has_velocity; });
    Table& layers = out.layers;
    layers.notes = {command,
                    "one row per layer k: k w <= s < (k + 1) w from the rough wall; density_peak the s of its highest "
                    "density; mean_flow and strain_rate from the one-frame velocities inside it (strain_rate the slope of "
                    "v_x against s); frames_per_velocity the displacement interval of the experiment's method; "
                    "decay_strain and decay_time where psi_xz first falls below 1/e (decay_strain nan in a layer "
                    "without shear), psi_min its least value after lag 0" +
                        std::string(truth ? "; true_: from the true velocities over the same pairs" : "")};
    layers.columns = {{"layer", "1"}, {"s_from", "d"}, {"s_to", "d"}, {"density_peak", "d"}, {"mean_flow", "d/time"},
                      {"strain_rate", "1/time"}, {"frames_per_velocity", "1"}, {"velocity_interval", "time"},
                      {"samples", "1"}, {"decay_strain", "1"}, {"decay_strain_err", "1"}, {"decay_time", "time"},
                      {"decay_time_err", "time"}, {"psi_min", "1"}, {"psi_min_err", "1"}};
    if (truth)
        for (const auto& [name, unit] : {std::pair{"true_decay_strain", "1"}, {"true_decay_strain_err", "1"}, {"true_decay_time", "time"},
                                          {"true_decay_time_err", "time"}, {"true_psi_min", "1"}, {"true_psi_min_err", "1"}})
            layers.columns.push_back({name, unit});
    const bool order = o.box > 0.0 || o.open_window;
    Estimates q6_xz, q6_xy;
    if (order) {
        q6_xz = vorticity_plane_order(tables, o);
        q6_xy = shear_plane_order(tables, o);
        for (const char* name : {"q6_xz", "q6_xz_err", "psi6_squared_xz", "psi6_squared_xz_err", "q6_xy", "q6_xy_err",
                                 "psi6_squared_xy", "psi6_squared_xy_err"})
            layers.columns.push_back({name, "1"});
        const std::string bonds = o.box > 0.0 ? "periodic of length " + format_number(o.box) + " d"
                                              : "open: only the bonds of centres 2 d inside the layer's extent";
        layers.notes.push_back("q6_xz: the planar bond order of the layer's centres in the vorticity plane (x-z, " + bonds +
                               "; Delaunay bonds), q6 = |sum exp(6 i theta)| / B, averaged over every " +
                               std::to_string(o.q6_every) + "th frame; q6_xy the same in the shear plane (x-y) over slabs of "
                               "equal thickness (at least 1 d) in z triangulated across the channel (" +
                               (o.box > 0.0 ? std::string("periodic in x") : std::string("open, bonds of centres 2 d inside in x")) +
                               "; open in y; bonds longer than " + format_number(longest_shear_plane_bond) +
                               " d left out, the hull's along the walls); psi6_squared its estimate without the 1/sqrt(B) "
                               "floor of random bonds");
    }
    for (int k = 0; k < o.layers; ++k) {
        LayerResult layer = layer_tables(all, k, o, profile.mean_flow[k], profile.strain_rate[k], command);
        std::vector<double> row = {static_cast<double>(k), k * o.layer_width, (k + 1) * o.layer_width, peaks[k],
                                   profile.mean_flow[k], profile.strain_rate[k], static_cast<double>(layer.frames_per_velocity),
                                   layer.frames_per_velocity * all.front().frame_interval, layer.samples};
        for (int m = 0; m < (truth ? 6 : 3); ++m) {
            row.push_back(layer.bias[m]);
            row.push_back(layer.bias_error[m]);
        }
        if (order)
            for (const Estimates* q6 : {&q6_xz, &q6_xy})
                for (int m = 0; m < 2; ++m) {
                    row.push_back(q6->value[2 * k + m]);
                    row.push_back(q6->error[2 * k + m]);
                }
        layers.rows.push_back(row);
        out.psi.push_back(std::move(layer.psi));
        out.msd.push_back(std::move(layer.msd));
    }
    return out;
}

}  // namespace

}  // namespace analysis
