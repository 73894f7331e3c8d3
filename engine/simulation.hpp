// The event-driven engine: smooth hard spheres (d = 1, m = 1) in a cubic periodic box with optional
// Lees–Edwards shear, advanced from collision to collision.
//
// Hot-path design (after Smallenburg's EDMD): every particle keeps its own time and is only moved
// when something happens to it; every particle has exactly one scheduled event, the earlier of its
// next collision and its next change of neighbourhood; a per-particle collision counter marks a
// predicted collision stale when the partner has collided since. Two ways to find the partners:
// - cell lists (always under shear): cells at least one diameter wide, so a particle's collision
//   partners lie in the 27 cells around it, and its neighbourhood changes when it crosses a cell
//   face; across the sheared boundary the facing row of cells slides with Δ(t), so 4 columns are
//   scanned there and one more whenever the offset moves by a cell width (a "shift" event, see
//   lees_edwards.hpp);
// - neighbour lists (at rest, `neighbour_shell` δ > 0): each sphere keeps a shell centre c_i and
//   the list of spheres whose centres are within 1 + δ of it. While every sphere stays within δ/2
//   of its centre, two spheres off each other's lists are more than 1 apart, so only listed
//   partners can collide; a sphere reaching δ/2 (a "shell exit") takes its position as its new
//   centre and rebuilds its list from the cells, which hold centres and are 1 + δ wide. A scan then
//   reads about ten neighbours instead of the 27 cells' twenty-six.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "calendar.hpp"
#include "checkpoint.hpp"
#include "dynamics.hpp"
#include "huge_pages.hpp"
#include "lees_edwards.hpp"
#include "vec3.hpp"

namespace edmd {

// The kinematic state the collision loop reads together: one 64-byte record per particle.
struct alignas(64) Particle {
    Vec3 position;               // at `time`, inside the primary box up to round-off
    double time = 0.0;           // the particle's own clock
    Vec3 velocity;               // lab frame
    std::uint32_t collisions = 0;  // bumped at each collision; marks predictions stale
    std::int32_t cell = 0;
};
static_assert(sizeof(Particle) == 64);

enum class EventKind { collision, stale, cell_crossing, shell_exit, boundary_shift };

struct StepResult {
    EventKind kind;
    double time;
    int i = -1, j = -1;  // the pair for a collision; i alone for a crossing or stale prediction
};

// Sums since the start of averaging (begin_averaging); never normalised here.
struct Accumulators {
    double start_time = 0.0;
    std::int64_t start_collisions = 0;
    double dissipated = 0.0;                      // Σ ¼(1−e²)(g·n)²
    std::array<double, 9> collisional{};          // Σ r_ij,a Δp_i,b  (row-major a,b)
    std::array<double, 6> kinetic{};              // ∫ Σ Δu_a Δu_b dt: xx yy zz xy xz yz
};

// Work of the Lees–Edwards boundary over the summed interval: −γ̇ (∫ΣΔu_xΔu_y dt + Σ_coll r_y Δp_x)
// = −γ̇ V t P_xy. With it, E(t1) − E(t0) = W − D holds to round-off.
inline double shear_work(const Accumulators& sums, double shear_rate) {
    return -shear_rate * (sums.kinetic[3] + sums.collisional[3]);
}

// The kinetic sums (xx yy zz xy xz yz) as a full row-major 3×3 tensor.
inline std::array<double, 9> kinetic_tensor(const Accumulators& sums) {
    const auto& k = sums.kinetic;
    return {k[0], k[3], k[4], k[3], k[1], k[5], k[4], k[5], k[2]};
}

struct Counters {
    std::int64_t collisions = 0, events = 0, stale = 0, crossings = 0, shifts = 0;
    std::int64_t shell_exits = 0;  // neighbour-list rebuilds (lists only)
    std::int64_t scans = 0;      // full neighbour scans (predictions from scratch)
    std::int64_t overlaps = 0;   // collisions found overlapping by more than 1e-12 d
    double max_overlap = 0.0;    // largest overlap seen at a collision, in d
};

class Simulation {
public:
    Simulation(const Dynamics& dynamics, std::vector<Vec3> positions, std::vector<Vec3> velocities);

    StepResult step();

    // Runs until `count` more collisions have happened.
    void run_collisions(std::int64_t count);

    int size() const { return static_cast<int>(particles_.size()); }
    // Spheres are named by the index they were given at construction (their id). Internally they
    // are renumbered now and then so that neighbours in space are neighbours in memory.
    double time() const { return time_origin_ + now_; }
    double next_event_time();
    // The dynamics as given: the box and the shear rate are the boundary's, the rest the rule's.
    Dynamics dynamics() const {
        Dynamics d;
        static_cast<CollisionRule&>(d) = rule_;
        d.box_length = boundary_.box_length;
        d.shear_rate = boundary_.shear_rate;
        return d;
    }
    void set_restitution(double e) { rule_.restitution = e; }
    const Counters& counters() const { return counters_; }
    Vec3 velocity(int id) const { return particles_[index_of_[id]].velocity; }
    std::array<std::int32_t, 3> image(int id) const { return images_[index_of_[id]]; }
    const LeesEdwards& boundary() const { return boundary_; }
    bool neighbour_lists() const { return lists_; }  // false: cell lists (under shear, or the box is too small)
    double neighbour_shell() const { return shell_; }  // δ of the lists; 0 with cell lists
    double offset(double t) const { return boundary_.offset(t - time_origin_); }

    // Read-only views at time t >= the particles' own times (extrapolated along free flights).
    Vec3 position_at(int id, double t) const;
    // The position in the primary box and the image count that go with it (for snapshots): with
    // neighbour lists a sphere may be up to δ/2 past a face until its next shell exit.
    void wrapped_position_at(int id, double t, Vec3& r, std::array<std::int32_t, 3>& image) const;
    Vec3 fluctuating_velocity_at(int id, double t) const;  // Δu = v − γ̇ (y − L/2) e_x
    // A trajectory coordinate whose differences are displacements with the affine part removed
    // (docs/design.md): x = ∫₀ᵗ Δu_x dt along every flight, y and z the unwrapped position. Continuous
    // across Lees–Edwards crossings.
    Vec3 affine_free_position_at(int id, double t) const;
    // Both at time t for every sphere, as floats in columns indexed by id (the correlator's sample):
    // velocity[a][id] = Δu_a, displacement[a][id] = affine-free a less reference[id][a], the
    // difference taken in double. One pass in id order: the same values as the calls above.
    void observe_at(double t, const Vec3* reference, float* const velocity[3], float* const displacement[3]) const;
    double kinetic_energy_at(double t) const;             // ½ Σ |Δu|²
    Vec3 momentum() const;                                // Σ v (lab frame)
    Vec3 fluctuating_momentum_at(double t) const;         // Σ Δu

    // Averaging over a phase: zero the sums now; read them (completed up to `now`) later.
    // The whole dynamical state, for checkpoints. restore() expects a Simulation built from the same
    // config (so the box and cells match) and leaves it exactly as the saved one was.
    void save(StateWriter& out) const;
    void restore(StateReader& in);

    void begin_averaging();
    Accumulators averages() const { return flights_counted_to(now_); }
    Accumulators averages_at(double t) const;  // flights in progress counted up to t >= time()
    // The Lees–Edwards offset without the modulo, γ̇ L t: with it, position + image · box edges is the
    // continuous (unwrapped) trajectory (image x counts the whole boxes the modulo took off).
    double unwrapped_offset(double t) const { return boundary_.image_speed() * t; }


private:
    struct Event {
        int partner = -1;             // >= 0: collision; -1 - code: crossing of face `code`
        std::uint32_t partner_collisions = 0;
    };
    // What the last full scan of a particle found besides the event it scheduled: its next cell
    // crossing and the runner-up collision. When the scheduled collision turns stale (the partner
    // collided first), the runner-up or the crossing takes its place without a new scan.
    struct Plan {
        double crossing_time = 0.0;  // local time (see time_origin_)
        double backup_time = 0.0;    // local time, when backup_partner >= 0
        int backup_partner = -1;     // >= 0: runner-up collision; -1: none known
        std::uint32_t backup_collisions = 0;
        int crossing_face = -1;
        bool complete = false;       // no collision before the crossing besides event and backup
    };
    // The two earliest collisions a scan has found so far (relative times).
    struct Candidates {
        double first, second;
        int first_partner = -1, second_partner = -1;
        void offer(double t, int j) {
            if (t >= second) return;
            if (t < first) {
                second = first;
                second_partner = first_partner;
                first = t;
                first_partner = j;
            } else {
                second = t;
                second_partner = j;
            }
        }
    };

    // The two neighbour searches, chosen once at set-up (lists_) and dispatched once per event
    // (step, predict): each is a type whose overloads below are its part of the hot path, so the
    // compiler makes one copy of step, collide and predict for each and neither tests a flag.
    // - scan_neighbours: the next change of neighbourhood (its time, and `face`) and the collisions
    //   before it, offered to `found`;
    // - change_neighbourhood: that change happening (a cell crossing, or a shell exit and rebuild);
    // - prefetch_list, prefetch_neighbours: what the search reads of a sphere's neighbours, ahead.
    struct CellScan {  // cell lists 1 d wide (under shear, or the box too small for lists)
        static constexpr bool cells_grow = false;  // a cell's capacity is Kepler's bound: never grows
    };
    struct ShellLists {  // neighbour lists of the spheres within 1 + δ (at rest; neighbour_lists.cpp)
        static constexpr bool cells_grow = true;  // cells 1 + δ wide, of a small capacity that grows
    };
    template <typename Search>
    StepResult step_with();
    template <typename Search>
    void predict_with(int i);
    double scan_neighbours(int i, const Particle& p, int& face, Candidates& found, CellScan);
    double scan_neighbours(int i, const Particle& p, int& face, Candidates& found, ShellLists);
    StepResult change_neighbourhood(int i, int face, CellScan);
    StepResult change_neighbourhood(int i, int face, ShellLists);
    void prefetch_list(int, CellScan) const {}
    void prefetch_list(int i, ShellLists) const;
    void prefetch_neighbours(int, CellScan) const {}
    void prefetch_neighbours(int i, ShellLists) const;

    void build_cells();
    // (cx, cy, cz) of a cell, cell = (cz n + cy) n + cx. Computed, not looked up: a table of
    // every cell's coordinates misses the cache in large systems, two divisions do not.
    std::array<int, 3> coordinates_of(int cell) const {
        const int n = boundary_.cells;
        const int row = cell / n;
        return {cell - row * n, row % n, row / n};
    }
    void advance(int i);
    void predict(int i);  // for the cold parts: predict_with the run's search
    void predict_near_boundary(int cx, int cy, int cz);
    bool take_backup(int i);
    double crossing_time(int i, const std::array<int, 3>& index, int& face) const;  // index: i's cell (cx, cy, cz)
    void gather(int cell, int shift);
    int add_shift(Vec3 shift, double shift_vx);
    void gather_sheared_columns(int cz, int first_raw, int count, int side);
    template <int chunk, typename Separation, typename Partner>
    static void offer_nearest(int count, const Separation& separation, const Partner& partner, Candidates& found);
    template <bool shifted>
    void evaluate_gathered(int i, Vec3 ri, Vec3 vi, Candidates& found) const;
    template <typename Search>
    void collide(int i, int j);
    void cross(int i, int face);
    // Neighbour lists (lists_ only).
    double shell_exit_time(int i) const;
    void evaluate_list(int i, Vec3 ri, Vec3 vi, Candidates& found) const;
    void link_neighbours(int i, bool greater_only);
    void unlink_neighbours(int i);
    void add_to_list(int i, int j, int shift_code);
    void rebuild(int i);
    void offer_new_partner(int j, int i, int code);  // code: the image of i that j's entry names
    void shift_boundary();
    void insert_in_cell(int i, int cell, bool cells_grow);
    void remove_from_cell(int i);
    double add_kinetic_integral(const Particle& p, double t0, double t1, std::array<double, 6>& sum) const;
    double fluctuating_x_integral(const Particle& p, double t0, double t1) const;
    std::pair<double, double> fluctuating_x_line(const Particle& p, double t0) const;
    void retune_calendar();
    void reorder(bool reschedule);
    template <typename Search>
    void prefetch_records(int i) const;
    template <typename Search>
    void prefetch_ahead(int i);
    double rebase_time();
    Accumulators flights_counted_to(double local_time) const;
    template <typename Archive, typename Self>
    static void transfer(Archive& archive, Self& self);
    Vec3 position_of(int i, double t) const;

    CollisionRule rule_;
    LeesEdwards boundary_;  // the one copy of the box edge and the shear rate
    LargeArray<Particle> particles_;
    LargeArray<Event> events_;
    LargeArray<Plan> plans_;
    LargeArray<std::array<std::int32_t, 3>> images_;
    LargeArray<double> affine_free_x_;  // ∫ Δu_x dt up to the particle's own time
    LargeArray<std::int32_t> identity_, index_of_;  // internal index -> id, and back
    LargeArray<double> last_collision_;
    LargeArray<std::int32_t> rapid_collisions_;
    // Cells as fixed-capacity arrays of particle indices. The capacity is the most spheres that fit
    // in a cell without overlapping (Kepler's bound on the cube one radius larger), so it never
    // overflows unless the spheres overlap.
    int cell_capacity_ = 0;
    LargeArray<std::int32_t> cell_count_, cell_slots_, slot_in_cell_;
    // Scratch for one scan: the gathered neighbours, and which image shift each one needs.
    std::vector<std::int32_t> gathered_;
    std::vector<std::uint8_t> gathered_shift_;
    int gathered_count_ = 0, shift_count_ = 0;
    std::array<Vec3, 32> shift_table_{};
    std::array<double, 32> shift_vx_table_{};
    std::array<int, 27> stencil_offsets_{};  // cell index steps to the 27 cells around an inner cell
    // Neighbour lists: particle i's entries are list_[i * list_capacity_ + k], k < list_count_[i],
    // each (j << 5) | image, image = 9 (sz + 1) + 3 (sy + 1) + (sx + 1) naming the periodic image
    // r_j + L (sx, sy, sz) nearest to i when the pair was listed (list_shift_ holds the 27 shifts).
    // The capacity grows by 4 when a list would overflow; it depends on the state only.
    bool lists_ = false;
    double shell_ = 0.0;
    LargeArray<Vec3> centre_;
    int list_capacity_ = 0;
    LargeArray<std::int32_t> list_, list_count_;
    std::array<Vec3, 27> list_shift_{};
    LargeArray<std::uint32_t> mark_;  // scratch for rebuild: stamp of the old neighbours
    std::uint32_t stamp_ = 0;
    EventCalendar calendar_;
    Counters counters_;
    Accumulators sums_;
    // Time is kept as time_origin_ + now_: every clock inside the engine (now_, the particles'
    // times, the calendar, plans, the Lees–Edwards epoch) counts from time_origin_, which moves up
    // to the present at every renumbering. So the dynamics never computes with times of 10^4 τ,
    // whose last bit (~10^-12 τ) would show up as 10^-11 d overlaps in long runs; only the public
    // interface, which takes and gives the run's time, adds or subtracts the origin.
    double time_origin_ = 0.0;
    double now_ = 0.0;
    double half_box_ = 0.0;
    std::int64_t next_retune_ = 0;
    std::int64_t next_reorder_ = 0;
};

}  // namespace edmd
