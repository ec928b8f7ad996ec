// Run configuration: typed structs in SI units, the key table behind parsing and printing, and
// loading.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "geometry/cylinder.hpp"

namespace CLI {
class App;
}

namespace cylpack {

// Defaults are the paper's Table 2 (seed paper, section 3) at L/D = 1; the rest is ours.
// Integers are std::int64_t because that is what TOML stores; the key table states each range.

struct ParticleConfig {
    std::int64_t count = 10000;
    double aspect_ratio = 1.0;           // L/D
    double equivalent_diameter = 0.010;  // d_p (m): V = pi d_p^3 / 4 (equal-volume convention)
    double density = 2500.0;             // kg/m^3

    bool operator==(const ParticleConfig&) const = default;
};

struct MaterialConfig {
    double youngs_modulus = 1.0e7;  // Pa
    double poisson_ratio = 0.30;
    double sliding_friction = 0.3;    // mu_s (eq. 4)
    double rolling_friction = 0.002;  // mu_r (eq. 5)
    double normal_damping = 0.3;      // mu_n, a damping ratio (eq. 3)
    double tangential_damping = 0.3;  // mu_t (eq. 4)
    double flat_smoothing = 1.0;      // kappa of the energy-consistent contact; 0 = off

    bool operator==(const MaterialConfig&) const = default;
};

// Periodic in x and y, flat bottom wall at z = 0 of the particles' material, open top: fixed by the
// paper's set-up, so not keys.
struct BoxConfig {
    double width_x = 0.2;  // m
    double width_y = 0.2;  // m
    double height = 2.0;   // m

    bool operator==(const BoxConfig&) const = default;
};

// The walls around the box (walls/container.hpp).
struct ContainerConfig {
    std::string shape = "periodic_box";  // "periodic_box", "box" or "tube"
    double diameter = 0.0;               // m, inner diameter of the tube; 0 = the smaller width

    // The tube's inner diameter that a run uses (m): diameter, or the smaller box width for 0.
    double tube_diameter(const BoxConfig& box) const {
        return diameter > 0.0 ? diameter : (box.width_x < box.width_y ? box.width_x : box.width_y);
    }

    bool operator==(const ContainerConfig&) const = default;
};

struct RunConfig {
    std::int64_t seed = 1;
    double time_step = 0.0;            // s; 0 = derived from the Rayleigh and Hertz times
    double max_time = 10.0;            // s of simulated time
    std::int64_t max_steps = 0;        // 0 = unlimited
    std::int64_t threads = 0;          // 0 = all cores
    double checkpoint_interval = 1.0;  // s of simulated time; 0 = no checkpoints
    double overlap_limit = 0.75;       // of the smallest particle dimension: deeper stops the run

    bool operator==(const RunConfig&) const = default;
};

struct InsertionConfig {
    double initial_speed = 0.1;  // m/s: speeds uniform in [0, initial_speed], random direction
    double fill_bottom = 0.0;    // m: particles are placed between this height and box.height

    bool operator==(const InsertionConfig&) const = default;
};

struct SettlingConfig {
    double kinetic_energy_threshold = 1.0e-5;  // mean kinetic energy per particle / (m g d_p)
    double hold_time = 0.1;                    // s the threshold must hold
    double local_damping = 0.3;                // alpha of the local damping, in [0, 1)
    double damping_onset = 1.0e-2;             // it acts below this windowed energy / (m g d_p)

    bool operator==(const SettlingConfig&) const = default;
};

struct OutputConfig {
    std::string directory;  // empty = runs/<timestamp>
    bool vtk_frames = true;
    std::string vtk_encoding = "binary";  // of the .vtp files: "binary" (zlib) or "ascii"
    double frame_interval = 0.1;          // s of simulated time between VTK frames
    bool surface_mesh = true;             // settled packing as a triangulated cylinder surface
    bool analysis = true;                 // `cylpack analyze` at the end of a run
    bool report = true;                   // `cylpack report` at the end of a run

    bool operator==(const OutputConfig&) const = default;
};

struct Config {
    ParticleConfig particles;
    MaterialConfig material;
    BoxConfig box;
    ContainerConfig container;
    RunConfig run;
    InsertionConfig insertion;
    SettlingConfig settling;
    OutputConfig output;

    bool operator==(const Config&) const = default;
};

// The particle shape of a configuration: the equal-volume cylinder of its d_p and L/D.
inline Cylinder particle_shape(const ParticleConfig& particles) {
    return equal_volume_cylinder(particles.equivalent_diameter, particles.aspect_ratio);
}

// Thrown for every problem found while loading; what() lists all of them, one per line.
class ConfigError : public std::runtime_error {
  public:
    explicit ConfigError(std::vector<std::string> problems);
    const std::vector<std::string>& problems() const { return problems_; }

  private:
    std::vector<std::string> problems_;
};

// Permitted interval of a numeric key; an open end excludes the bound itself.
struct NumericRange {
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
    bool min_open = false;
    bool max_open = false;

    bool contains(double value) const;  // false for NaN
    std::string describe() const;       // "> 0", ">= 0", "[0.05, 20]", "(-1, 0.5)", "any"
};

// Typed access to one field of a Config, so that one table can parse, check and print every key.
template <class T>
struct FieldAccess {
    T& (*get)(Config&);
    const T& (*read)(const Config&);
};
using Field = std::variant<FieldAccess<std::int64_t>, FieldAccess<double>, FieldAccess<bool>,
                           FieldAccess<std::string>>;

// One configuration key: the single source of truth for its name, type, unit, meaning and range.
// Its default is the field's value in Config{}, so the struct above holds the only copy of it.
struct KeyDescriptor {
    std::string_view key;      // "table.name"
    std::string_view unit;     // SI unit, "-" when dimensionless
    std::string_view meaning;  // one line for the printed config
    NumericRange range;        // numeric keys only
    std::string_view reason;   // why the range is what it is; empty when obvious
    Field field;
    std::span<const std::string_view> choices = {};  // string keys: the allowed values; empty = any

    std::string_view table() const { return key.substr(0, key.find('.')); }
    std::string_view name() const { return key.substr(key.find('.') + 1); }
    std::string_view type_name() const;  // "integer", "floating-point number", "boolean", "string"
};

std::span<const KeyDescriptor> config_keys();

// A key whose value differs between two configs, both values as text (%.17g for reals).
struct KeyDifference {
    std::string_view key;
    std::string value_a, value_b;
};
std::vector<KeyDifference> differing_keys(const Config& a, const Config& b);
const KeyDescriptor* find_config_key(std::string_view key);

// Defaults <- TOML file (if given) <- `key=value` overrides in order (value as a TOML scalar; a
// string key also takes a bare word). Throws ConfigError naming file, line, key and value of every
// problem, validation included.
Config load_config(const std::optional<std::filesystem::path>& file,
                   const std::vector<std::string>& overrides = {});

// As load_config, with the TOML given as text; source_name stands for the file in messages.
Config parse_config(std::string_view toml_text, std::string_view source_name,
                    const std::vector<std::string>& overrides = {});

// Every range and consistency problem of a config, one message each; empty when it is valid.
std::vector<std::string> validate_config(const Config& config);

// The config as TOML with a comment (meaning, unit, range) above every key; parses back to the
// same Config bit for bit. Used for `cylpack config` and a run directory's config.toml.
std::string to_toml(const Config& config);

// The reference of every key as Markdown, by table: name, unit, default (Config{}), allowed range
// with its reason, meaning. `cylpack config --markdown` prints it; docs/config.md is its output.
std::string config_reference_markdown();

// Adds the repeatable `--set key=value` option of the commands that load a config.
void add_set_option(CLI::App& command, std::vector<std::string>& overrides);

}  // namespace cylpack
