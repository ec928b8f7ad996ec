// The DEM time loop: structure-of-arrays particle state, sorted contact arrays with tangential
// history, deterministic force reduction, rigid-body integration, settling and safety checks.
//
// One step (rigid_body.hpp explains the split of the integrator):
//   1. first_half_step of every particle with the forces of the last step; x/y wrapped into the
//      periodic box (contact history is keyed by ids, so a wrap does not disturb it);
//   2. the neighbour grid is rebuilt only when some particle has moved more than skin / 2;
//   3. narrow phase of every candidate pair (j taken at the minimum image of x_j - x_i), in
//      parallel blocks that pack their touching pairs; then the touching pairs are placed in the
//      grid's (i, j) order and merged with the previous step's sorted contact array to carry
//      each surviving contact's tangential history (Chrono DEM-Engine style); contacts that ended
//      drop their history;
//   4. the contact law of every contact, in parallel, each result into its own slot; then each
//      particle against every wall of the container (walls/wall.hpp), its touching wall contacts
//      placed in (particle, wall, feature) order and given the tangential history of the same
//      key from the last step;
//   5. per particle, gravity plus its wall contacts and its pair contacts, each summed in array
//      order (the pairs through a CSR index built serially): the same bits for any thread count;
//   6. second_half_step; NaN and overlap checks; kinetic energy and the settling clock.
//
// Settling (settled_now()): the mean kinetic energy per particle over m g d_p, averaged over a
// window of 0.2 x hold_time in whole steps, must stay below the threshold for hold_time. Measured
// on small pours (60 and 200 particles, L/D = 1): a resting bed keeps 1-6e-6 m g d_p, 60-85 %
// rotational, carried by a few particles spinning at 0.3-1 rad/s with sliding contacts, and
// single steps rise above 1e-5. The source is the narrow phase: on ~3 % of the pair contacts
// per step (band-edge, face-edge, band-band-skewed) the contact point hops by up to one particle
// diameter while overlap and normal barely change, so the torque of the contact force jumps
// (reproducer in tests/engine_test.cpp). Not the source: the rolling regularisation (the
// offenders turn at 30-100 x w_s), dropped history (pairs and floor contacts do not flicker
// in and out), the floor point (continuous by construction). A criterion on the instantaneous
// value is reset by every hop; the window averages them out, while an avalanche (0.05 s at
// 100 x the threshold) still resets it.
//
// What a formed bed waits for before it settles is its lowest elastic mode, the column
// breathing vertically at ~14 Hz with 2.5 % of critical damping (docs/settling.md);
// settling.local_damping (model/local_damping.hpp) damps it once the windowed energy is below
// settling.damping_onset (local_damping_active(), decided from the saved window).
//
// Stable ids: particles are never reordered in memory, so the id of a particle is its index and
// the grid's sorted (i, j) order is the (id_i, id_j) order the history merge needs.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact/contact_geometry.hpp"
#include "contact/cylinder_plane.hpp"
#include "contact/separation_hint.hpp"
#include "contact/warm_start.hpp"
#include "engine/neighbor_grid.hpp"
#include "engine/rigid_body.hpp"
#include "geometry/cylinder.hpp"
#include "model/gravity.hpp"
#include "model/hertz_mindlin.hpp"
#include "model/time_step.hpp"
#include "walls/container.hpp"

namespace cylpack {

// A NaN or an excessive overlap: the run cannot go on. step is the step at which it was found;
// the ids are the particles involved (id_j = -1 for the floor or when only one is involved).
class SimulationError : public std::runtime_error {
  public:
    SimulationError(const std::string& message, std::int64_t step, std::int64_t id_i,
                    std::int64_t id_j)
        : std::runtime_error(message), step_(step), id_i_(id_i), id_j_(id_j) {}
    std::int64_t step() const { return step_; }
    std::int64_t id_i() const { return id_i_; }
    std::int64_t id_j() const { return id_j_; }

  private:
    std::int64_t step_, id_i_, id_j_;
};

// Insertion could not place all particles, or the set-up (time step, box) is refused.
class SetupError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// Everything the time loop needs, in SI units; from a Config by simulation_settings()
// (io/simulation_config.hpp).
struct SimulationSettings {
    Material material;
    PeriodicBox box;  // x/y periodic for periodic_box; z from the floor at 0 up to box.height
    // The walls around the box (walls/container.hpp); a shape other than periodic_box makes x
    // and y non-periodic, whatever box.periodic_x and box.periodic_y say.
    ContainerShape container = ContainerShape::periodic_box;
    double tube_diameter = 0.0;                 // m, inner, for ContainerShape::tube
    Vec3 gravity{0.0, 0.0, -standard_gravity};  // m/s^2
    bool floor = true;                          // the plane z = 0, normal +z
    double time_step = 0.0;                     // s, > 0
    double skin = 0.0;                          // m; 0 = chosen at each rebuild (simulation.cpp)
    int threads = 1;                            // 0 = all cores
    double max_time = 10.0;                     // s
    std::int64_t max_steps = 0;                 // 0 = unlimited
    double kinetic_energy_threshold = 1e-5;     // mean kinetic energy / (m g d_p)
    double hold_time = 0.1;                     // s
    // Settled (settled_now()): the mean of the relative kinetic energy over the last
    // settling_window_fraction x hold_time (in whole steps) stays below the threshold for
    // hold_time. The window filters the single-step spikes of a resting bed (face-down particles
    // rocking on the point contact law, contact points hopping between scenarios) that reset a
    // criterion on the instantaneous value; an avalanche, which lasts longer, still resets it.
    double settling_window_fraction = 0.2;
    // Local damping (model/local_damping.hpp) of every particle's force and torque, applied
    // while the windowed relative kinetic energy (complete window) is below damping_onset.
    double local_damping = 0.3;
    double damping_onset = 1e-2;
    double equivalent_diameter = 0.01;   // d_p, m: the settling scale m g d_p
    double max_relative_overlap = 0.75;  // of the smallest particle dimension: beyond, stop
    // Keep per candidate pair the direction that proved it separated, and test it first next
    // step (temporal coherence). It only short-cuts a proof of separation, so the results are the
    // same bits with it off; the switch is there for the test that shows it and for benchmarks.
    bool separation_cache = true;
    // With flat_smoothing > 0, solve a pair that touched at the last step from that step's contact
    // when a bound on the motion since proves that no other basin can hold a lower minimum
    // (warm_smoothed_contact in contact/smoothed_contact.hpp), instead of the global search. The
    // result is the same fixed point to the solver's tolerance, not the same bits; the switch is
    // for the test that compares the two and for benchmarks.
    bool warm_start = true;
    // kappa of the contact law's domes and barrels (material.flat_smoothing,
    // contact/smoothed_contact.hpp); 0 = the contact-section point of collide().
    double flat_smoothing = 1.0;
};

// What insert_particles places, in SI units; from a Config by insertion_settings()
// (io/simulation_config.hpp).
struct InsertionSettings {
    std::int64_t count = 0;
    Cylinder shape;
    double width_x = 0.0, width_y = 0.0;  // m, the periodic box
    double height = 0.0;                  // m, the top of the fill region
    double fill_bottom = 0.0;             // m, its bottom
    std::int64_t seed = 1;
    double initial_speed = 0.0;  // m/s, the largest insertion speed
};

// One touching pair, i < j (ids). The geometry's normal points from i to j's image next to i.
struct PairContact {
    std::int32_t i = 0;
    std::int32_t j = 0;
    ContactGeometry geometry;
    WarmStart warm;                 // for this pair's next step (contact/smoothed_contact.hpp)
    ContactHistory history_before;  // carried from the previous step (zero for a new contact)
    ContactForce force;             // this step's; force.history is carried to the next step
};

// One touching contact of a particle with a wall feature, keyed by (particle, wall, feature): the
// wall is an index into the container's walls, the feature one of its contacts with the particle
// (walls/wall.hpp). The geometry's normal points from the particle into the wall.
struct WallContact {
    std::int32_t particle = 0;
    std::int32_t wall = 0;
    std::int32_t feature = 0;
    ContactGeometry geometry;
    // Depth (m) of the saddle whose elastic force this contact's force includes, pulling towards
    // the wall (walls/wall.hpp); 0 where none. The wall's elastic energy counts -U of it.
    double saddle_overlap = 0.0;
    ContactHistory history_before;  // carried from the previous step (zero for a new contact)
    ContactForce force;             // this step's; force.history is carried to the next step
};

// The order of the wall contact array: by particle, then wall, then feature.
inline bool wall_contact_less(const WallContact& a, const WallContact& b) {
    if (a.particle != b.particle) return a.particle < b.particle;
    if (a.wall != b.wall) return a.wall < b.wall;
    return a.feature < b.feature;
}

// Everything the time loop carries from one step to the next, bit for bit: what a checkpoint
// stores (io/checkpoint.hpp) so that a resumed run continues to the same bits as an
// uninterrupted one. Per-particle arrays are indexed by id. Derived values that the next step
// reads before recomputing them (omega, per-particle kinetic energy, forces and torques of the
// last step for the first half kick, the wall contacts and their histories) are stored as they
// are rather than recomputed, so that no recomputation has to match the original's rounding.
// The neighbour list is not stored: it is a pure function of the positions at its last build,
// which are, so restore() rebuilds the same list and needs_rebuild() decides as it would have.
// No random numbers are drawn after insertion, so there is no generator state.
struct SimulationState {
    std::int64_t step_count = 0;
    double time_step = 0.0;              // s; must equal the settings' on restore
    std::vector<double> radius, length;  // m
    std::vector<Vec3> position, velocity, angular_momentum, angular_velocity;  // world
    std::vector<Quat> orientation;
    std::vector<Vec3> force, torque;              // of the last step, gravity included, world
    std::vector<double> particle_kinetic_energy;  // J
    std::vector<PairContact> pair_contacts;       // sorted by (i, j), histories in force.history
    std::vector<WallContact> wall_contacts;       // sorted by (particle, wall, feature)
    bool forces_ready = false;
    bool grid_built = false;
    double skin = 0.0;  // m, of the last build; 0 until the first
    std::vector<Vec3> grid_positions_at_build;
    std::int64_t neighbor_rebuilds = 0;
    double kinetic_energy = 0.0;  // J
    double max_overlap = 0.0;     // m
    // Settling detector (settled_now()): the ring of recent mean kinetic energies and the step
    // at which the current spell below the threshold began (-1: not below).
    std::vector<double> settling_window;
    std::int64_t settling_window_count = 0;
    double settling_window_sum = 0.0;
    std::int64_t hold_start_step = -1;
};

// Wall time (s, steady clock) spent in each part of the steps and force computations so far, and
// what the narrow phase saw. Diagnostics only: not part of the state, never read by the physics.
struct StepTimings {
    double integration = 0.0;      // both half steps, kinetic energy, safety checks
    double neighbor_search = 0.0;  // needs_rebuild and grid builds (with the cache carry-over)
    double narrow_phase = 0.0;     // collide() of every candidate pair
    double contact_merge = 0.0;    // touching pairs, history merge, CSR index
    double contact_law = 0.0;      // pair and wall contact forces (wall narrow phase included)
    double reduction = 0.0;        // per-particle sums of forces and torques
    std::int64_t force_computations = 0;
    std::int64_t candidate_pairs = 0;     // summed over force computations
    std::int64_t cached_separations = 0;  // candidates rejected by their cached axis
    std::int64_t warm_starts = 0;         // touching pairs solved from their last step's contact
    std::int64_t touching_pairs = 0;
    double total() const {
        return integration + neighbor_search + narrow_phase + contact_merge + contact_law +
               reduction;
    }
};

// Why a run stopped.
enum class StopReason { settled, time_limit, step_limit };
const char* stop_reason_name(StopReason reason);  // "settled", "time limit", "step limit"

// A snapshot of the run for progress lines (cheap to form each step).
struct Progress {
    std::int64_t step = 0;
    double time = 0.0;                     // s
    double kinetic_energy = 0.0;           // total, J
    double relative_kinetic_energy = 0.0;  // mean per particle / (m g d_p)
    std::size_t pair_contacts = 0;
    std::size_t wall_contacts = 0;
    double max_overlap = 0.0;  // m
};

struct RunSummary {
    StopReason reason = StopReason::time_limit;
    std::int64_t steps = 0;        // taken by this run() call
    std::int64_t total_steps = 0;  // since t = 0
    double simulated_time = 0.0;   // s, since t = 0
    double wall_time = 0.0;        // s of this run() call
    double steps_per_second = 0.0;
    double particle_steps_per_second = 0.0;
    double max_overlap = 0.0;     // m, at the end
    double kinetic_energy = 0.0;  // J, at the end
    double relative_kinetic_energy = 0.0;
    std::size_t particle_count = 0;
    std::size_t pair_contacts = 0;
    std::size_t wall_contacts = 0;
    std::int64_t neighbor_rebuilds = 0;
};

class Simulation {
  public:
    explicit Simulation(const SimulationSettings& settings);

    // Appends a particle and returns its id (= index). angular_velocity is world, rad/s.
    std::int64_t add_particle(const Cylinder& shape, const Pose& pose, Vec3 velocity = {},
                              Vec3 angular_velocity = {});

    // Random non-overlapping insertion of insertion.count particles in the fill region
    // (no two cylinders overlap, by the exact narrow phase, periodic in x/y for periodic_box; in a
    // closed container none touches a wall), axes uniform on the sphere, velocities of uniform
    // random direction and speed in [0, insertion.initial_speed]. insertion.seed fixes it. Throws
    // SetupError with the numbers if they do not fit.
    void insert_particles(const InsertionSettings& insertion);

    // Neighbour search, narrow phase, contact law and reduction at the current state; step()
    // calls it, and it is public so tests can look at contacts without moving anything.
    void compute_forces();

    // One time step. Throws SimulationError on NaN or excessive overlap.
    void step();

    // Steps until settled, max_time or max_steps; after_step (if set) runs after every step.
    RunSummary run(const std::function<void(const Simulation&)>& after_step = {});

    // Why run() would return at once, without a step: settled and held, or at max_steps or
    // max_time (a state restored from the checkpoint at the end of a finished run); nothing when
    // it would step.
    std::optional<StopReason> stop_before_step() const;

    Progress progress() const;

    // The whole carried state (SimulationState), and its restoration into a simulation made
    // from the same settings (no particles added). restore() checks sizes, ids and the time step
    // and throws std::invalid_argument naming the first inconsistency, leaving *this untouched.
    SimulationState state() const;
    void restore(const SimulationState& state);

    // State, by particle index (= id).
    std::size_t size() const { return position_.size(); }
    const std::vector<std::int64_t>& ids() const { return id_; }
    const std::vector<Vec3>& positions() const { return position_; }
    const std::vector<Vec3>& velocities() const { return velocity_; }
    const std::vector<Quat>& orientations() const { return orientation_; }
    const std::vector<Vec3>& angular_momenta() const { return angular_momentum_; }
    const std::vector<Vec3>& angular_velocities() const { return angular_velocity_; }
    const std::vector<double>& radii() const { return radius_; }
    const std::vector<double>& lengths() const { return length_; }
    // Total force and torque on each particle, gravity included (locally damped where
    // local_damping_active() was true when they were computed).
    const std::vector<Vec3>& forces() const { return force_; }
    const std::vector<Vec3>& torques() const { return torque_; }
    const std::vector<RigidBodyInertia>& inertias() const { return inertia_; }
    // Touching pairs sorted by (i, j), and touching wall contacts sorted by (particle, wall,
    // feature).
    const std::vector<PairContact>& pair_contacts() const { return contacts_; }
    // The scenario label of a pair contact at the present poses: collide()'s. A contact solved by
    // the warm start (SimulationSettings::warm_start) carries the label of its last full search,
    // which the poses may have moved past; outputs take this one.
    Scenario scenario_of(const PairContact& contact) const;
    const std::vector<WallContact>& wall_contacts() const { return wall_contacts_; }
    // The container's walls and their names (contacts.csv's `wall` column), by wall index.
    const Container& container() const { return container_; }
    // The contact of a particle with a wall feature, or nullptr where they do not touch.
    const WallContact* find_wall_contact(std::size_t particle, std::size_t wall,
                                         int feature = 0) const;
    // Its geometry, or an untouching one; wall 0 is the floor (where settings().floor).
    ContactGeometry wall_geometry(std::size_t particle, std::size_t wall = 0) const;

    const SimulationSettings& settings() const { return settings_; }
    std::int64_t step_count() const { return step_count_; }
    double time() const { return time_; }
    double kinetic_energy() const { return kinetic_energy_; }
    double relative_kinetic_energy() const;
    double max_overlap() const { return max_overlap_; }
    std::int64_t neighbor_rebuilds() const { return rebuilds_; }
    int thread_count() const { return threads_; }
    const StepTimings& timings() const { return timings_; }
    void reset_timings() { timings_ = StepTimings{}; }
    // The mean relative kinetic energy over the settling window (see SimulationSettings), and
    // the criterion in words for the run summary.
    double windowed_relative_kinetic_energy() const;
    // Whether the next force computation applies settling.local_damping.
    bool local_damping_active() const;
    std::string settling_criterion() const;

  private:
    void update_kinetic_energy();
    double next_skin() const;  // the skin for a rebuild of the neighbour list
    void check_safety() const;
    bool settled_now();
    bool settling_held() const;

    SimulationSettings settings_;
    int threads_ = 1;
    Container container_;  // the walls, from settings_.container

    // Particle state, structure of arrays.
    std::vector<std::int64_t> id_;
    std::vector<Vec3> position_, velocity_, angular_momentum_, angular_velocity_;
    std::vector<Quat> orientation_;
    std::vector<double> radius_, length_, bounding_radius_, kinetic_energy_of_;
    std::vector<RigidBodyInertia> inertia_;
    std::vector<Vec3> force_, torque_;

    // Contacts.
    NeighborGrid grid_;
    double skin_ = 0.0;
    std::vector<Vec3> unit_axis_;  // per particle, this step's normalized(axis(pose))
    // Per particle, the position and unit axis at the last force computation, and the bound on
    // the change of its support extents since: |displacement| + bounding radius * |axis change|
    // (the warm start's certificate, SimulationSettings::warm_start). Empty before the first.
    std::vector<Vec3> last_position_, last_unit_axis_;
    std::vector<double> motion_bound_;
    // A touching candidate pair as the narrow phase leaves it for the merge.
    struct TouchingPair {
        std::int32_t i, j;
        ContactGeometry geometry;
        WarmStart warm;
    };
    // Per block of candidates, its touching pairs packed at the front of the block's stretch.
    std::vector<TouchingPair> touching_;
    // Per candidate pair, the direction that proved it separated at its last narrow phase (zero
    // where none did), carried across rebuilds by (i, j); see SimulationSettings.
    std::vector<SeparationHint> candidate_hint_, previous_hint_;
    std::vector<CandidatePair> previous_candidates_;
    StepTimings timings_;
    std::vector<PairContact> contacts_, previous_contacts_;
    std::vector<std::size_t> merge_offset_;  // per block of candidates: first contact slot
    // Wall contacts, sorted by (particle, wall, feature), and last step's for the history.
    std::vector<WallContact> wall_contacts_, previous_wall_contacts_;
    // Per particle, its touching wall contacts packed at the front of its stretch of
    // walls x max_wall_features entries, and the count of each (then the CSR start, N + 1).
    std::vector<WallContact> wall_found_;
    std::vector<std::uint32_t> wall_contact_start_;
    std::vector<std::uint32_t> particle_contact_start_;  // CSR over contacts_, N + 1
    std::vector<std::uint32_t> particle_contact_entry_;  // 2 k + (1 if the particle is j)
    std::vector<std::uint32_t> particle_contact_fill_;

    bool forces_ready_ = false;
    std::int64_t step_count_ = 0;
    double time_ = 0.0;
    double kinetic_energy_ = 0.0;
    double max_overlap_ = 0.0;
    double smallest_dimension_ = std::numeric_limits<double>::infinity();
    double mean_mass_ = 0.0;
    std::int64_t rebuilds_ = 0;
    bool grid_built_ = false;
    // Settling detector (settled_now()).
    std::vector<double> settling_window_;     // ring of the last steps' relative kinetic energies
    std::int64_t settling_window_count_ = 0;  // entries pushed so far
    double settling_window_sum_ = 0.0;
    std::int64_t hold_start_step_ = -1;
};

}  // namespace cylpack
