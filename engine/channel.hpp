// The experiment's scene (Orpe et al., Fig. 1a; DESIGN "The experiment, simulated"): smooth
// inelastic spheres (d = 1, m = 1) falling under gravity along x, the flow direction, between two
// walls across y, x and z periodic with one edge `length`:
// - at y = 0 a flat plate carrying the rough wall, a layer of fixed beads of the same diameter
//   (infinite mass: a bead gives back the normal velocity times e and takes the impulse);
// - at y = width a flat smooth wall.
// Free centres stay in [½, width − ½] in y. No interstitial fluid (the paper estimates its drag
// below 10⁻² of gravity), no rotation, no friction: the scene models no more than Figs. 1, 2, 4 need.
//
// Event-driven like the periodic engine (simulation.hpp), but without its tuning: each free sphere
// keeps its own clock and one scheduled event (a collision with a free sphere, a bead or a wall, or
// its next cell crossing), a per-sphere collision counter marks predictions stale, and partners are
// found in the 27 cells around a sphere. Under one gravity two free spheres keep a linear relative
// motion (kernels.hpp); a free sphere against a bead or a cell face in x moves on a parabola
// (wall_kernels.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "calendar.hpp"
#include "checkpoint.hpp"
#include "dynamics.hpp"
#include "simulation.hpp"
#include "vec3.hpp"

namespace edmd {

struct ChannelScene {
    double length = 0.0;   // edge of the periodic x and z
    double width = 0.0;    // the plate at y = 0, the smooth wall at y = width
    double gravity = 0.0;  // acceleration along +x
    std::vector<Vec3> beads;  // the rough wall's fixed centres, x and z in [0, length)
};

// Sums since begin_averaging, completed to the time they are read at. With them the balances
// E(t1) − E(t0) = gravity_work − dissipated and P(t1) − P(t0) = N g (t1 − t0) e_x − the impulses
// hold to round-off.
struct ChannelSums {
    double start_time = 0.0;
    std::int64_t start_collisions = 0;
    double dissipated = 0.0;    // kinetic energy lost in collisions (free pairs, beads, walls)
    double gravity_work = 0.0;  // g Σ Δx over the free spheres' continuous trajectories
    // The momentum each wall took from the spheres: its x component from the beads is the rough
    // wall's shear force × time (flat walls take none in x); the y components its normal force × time.
    Vec3 bead_impulse, plate_impulse, wall_impulse;
};

// What one step did: a collision (with a free sphere `partner`, a bead `partner`, the plate or the
// wall), a cell crossing, or a stale prediction.
struct ChannelStep {
    enum Kind { stale, pair, bead, plate, wall, crossing } kind;
    double time;
    int sphere, partner;
};

// The channel cut from a periodic box of edge L (an fcc or compressed start): x and z keep the
// box's periodicity. rough: a random monolayer of beads resting on the plate (centres at y = ½,
// drawn from `seed` by random sequential addition), and the box's spheres with 1 <= y <= L − 1,
// lifted by ½; smooth: no beads, the box's spheres with ½ <= y <= L − ½. `kept` names each free
// sphere's index in the box.
struct ChannelStart {
    ChannelScene scene;
    std::vector<Vec3> positions, velocities;
    std::vector<int> kept;
};
ChannelStart cut_channel(const std::vector<Vec3>& positions, const std::vector<Vec3>& velocities, double box_length,
                         bool rough, double gravity, unsigned long seed);

class Channel {
public:
    // positions: free centres (x, z in [0, length), y in [½, width − ½]), none overlapping another
    // or a bead.
    Channel(ChannelScene scene, const CollisionRule& rule, std::vector<Vec3> positions, std::vector<Vec3> velocities);

    ChannelStep step();
    void run_collisions(std::int64_t count);  // until `count` more collisions (of any kind)
    double time() const { return now_; }
    double next_event_time();
    int size() const { return static_cast<int>(particles_.size()); }
    const ChannelScene& scene() const { return scene_; }
    const Counters& counters() const { return counters_; }

    // At time t >= time(), along the flights: the position in the box, the continuous one (plus
    // the periodic images crossed in x and z), the velocity.
    Vec3 position_at(int i, double t) const;
    Vec3 continuous_position_at(int i, double t) const;
    Vec3 velocity_at(int i, double t) const;
    std::array<std::int32_t, 2> image(int i) const { return images_[static_cast<std::size_t>(i)]; }  // boxes crossed in x, z
    // The invariant of the cell lists, for tests: sphere i at time t lies inside the cell it is
    // filed in, to within `tolerance` (a sphere filed in a wrong cell misses partners).
    bool in_own_cell(int i, double t, double tolerance) const;
    double kinetic_energy_at(double t) const;  // ½ Σ |v|², lab frame
    Vec3 momentum_at(double t) const;          // Σ v

    void begin_averaging();
    ChannelSums sums_at(double t) const;

    void save(StateWriter& out) const;
    void restore(StateReader& in);  // into a Channel built from the same scene, rule and start

private:
    enum Kind : std::int32_t { none, pair, bead, plate, wall, crossing };
    struct Particle {
        Vec3 position;  // at `time`
        double time = 0.0;
        Vec3 velocity;  // at `time`
        std::uint32_t collisions = 0;
        std::int32_t cell = 0;
    };
    struct Event {
        std::int32_t kind = none;
        std::int32_t partner = -1;  // the free sphere (pair), the bead (bead), the face 0..5 (crossing)
        std::uint32_t partner_collisions = 0;
    };

    Vec3 position_of(const Particle& p, double t) const;
    Vec3 velocity_of(const Particle& p, double t) const;
    void advance(int i);
    void predict(int i);
    double crossing_time(const Particle& p, int& face) const;  // relative to now
    int cell_of(Vec3 r) const;
    Vec3 nearest_separation(Vec3 a, Vec3 b) const;  // a − b through the nearest image in x and z
    void check_start() const;
    void cross(int i, int face);
    void collide_pair(int i, int j);
    void collide_bead(int i, int b);
    void collide_wall(int i, Kind which);
    double restitution_for(int i, int j) const;  // j < 0: a wall or bead
    void count_collision(int i);
    void check_overlap(double distance);
    void place_in_cell(int i);
    void remove_from_cell(int i);
    void retune_calendar();

    ChannelScene scene_;
    CollisionRule rule_;
    int cells_x_ = 0, cells_y_ = 0;  // cells along x (= along z) and y
    double cell_width_x_ = 0.0, cell_width_y_ = 0.0;
    std::vector<Particle> particles_;
    std::vector<Event> events_;
    std::vector<std::array<std::int32_t, 2>> images_;  // whole boxes crossed in x and z
    std::vector<double> last_collision_;
    std::vector<std::int32_t> rapid_collisions_;
    std::vector<std::vector<std::int32_t>> cell_spheres_, cell_beads_;
    EventCalendar calendar_;
    Counters counters_;
    ChannelSums sums_;
    double start_x_sum_ = 0.0;  // Σ continuous x at begin_averaging (the gravity work's origin)
    double now_ = 0.0;
    std::int64_t next_retune_ = 0;
};

}  // namespace edmd
