// The files of a run directory: packing.csv, contacts.csv, summary.json, and the run log.
#pragma once

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "engine/simulation.hpp"
#include "io/atomic_file.hpp"
#include "io/simulation_config.hpp"
#include "io/vtk_writer.hpp"

namespace cylpack::io {

inline constexpr std::string_view packing_header = "id,x,y,z,qw,qx,qy,qz,R,L,vx,vy,vz,wx,wy,wz";
// DESIGN.md's columns in its order, then `wall`: the wall's name in a wall row, empty otherwise.
inline constexpr std::string_view contacts_header =
    "i,j,partner,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz,wall";
// A wall row of contacts.csv has j = wall_id, -1, as in the VTK frames, partner `wall`, and the
// wall's name (Simulation::container().names: floor, x0, x1, y0, y1) in the `wall` column.

// One row per particle in id order; state numbers as %.17g (exact round trip); w is the world
// angular velocity, rad/s.
std::string packing_csv(const Simulation& simulation);

// One row per touching pair (i < j) in (i, j) order with partner = particle, then one per floor
// contact with j = -1, partner = wall and wall = floor; j is numeric in every row. n points from
// i to j (into the wall for a wall row); fn the normal force magnitude (N) and ft the tangential
// force on i (N).
std::string contacts_csv(const Simulation& simulation);

// The contact list of contacts_csv as a VTK line frame (vtk_writer.hpp): a pair contact from
// the centre of i to the nearest periodic image of j's centre in x and y, a floor contact from
// the centre to its contact point. time in s.
void write_contact_frame(const std::filesystem::path& path, const Simulation& simulation,
                         double time, VtkEncoding encoding = VtkEncoding::binary);

// Solid fraction N V / (A H_bed), crude: H_bed is the top of the highest particle (centre
// height plus its support extent along z), A the box floor area. The analysis issue computes
// the paper's slab measure; this is only a sanity figure for the summary.
double crude_solid_fraction(const Simulation& simulation);

// What the summary records besides the RunSummary.
struct RunDescription {
    TimeStepChoice time_step;
    double restitution = 0.0;            // head-on, of our clipped damping form
    double restitution_unclipped = 0.0;  // the value to give LIGGGHTS / EDEM
    double equivalent_diameter = 0.0;    // d_p, m
    int threads = 1;
    std::string error;  // a SimulationError's message, empty when none
    // What failed of the analysis and the report at the end of the pour, empty when nothing.
    std::string analysis_error, report_error;
    // A resumed run: the step it continued from, and the wall time of its earlier sessions (s;
    // NaN where the checkpoint did not record it, version 1). Zero for a fresh run.
    std::int64_t resumed_at_step = 0;
    double earlier_wall_time = 0.0;
};

std::string summary_json(const RunSummary& summary, const RunDescription& description,
                         const Simulation& simulation);

// What a directory given to `cylpack pour --out` holds: a finished run (summary.json), an
// interrupted one (checkpoint.bin without summary.json), or neither.
enum class RunDirectoryState { empty, finished, interrupted };
RunDirectoryState run_directory_state(const std::filesystem::path& directory);

// The files of a run directory that cylpack itself writes, those of them present in directory:
// config.toml, packing.csv, contacts.csv, summary.json, log.txt, checkpoint.bin,
// checkpoint_at_error.bin, particles.pvd, contacts.pvd, surfaces.vtp, analysis.json and the
// analysis's CSV files (`cylpack analyze --help`), frames/particles_<n>.vtp and
// frames/contacts_<n>.vtp, and in report/ the index.html, plots, scenes and pictures (*.html,
// *.png, *.svg, *.pdf, *.pov) of `cylpack report`; each also as the "<name>.tmp" an interrupted
// write leaves. Any other file (a user's notes, the sweep's sweep_child.log, run.lock) is not in
// the list. Sorted.
std::vector<std::filesystem::path> run_files(const std::filesystem::path& directory);

// Removes run_files(directory), then frames/ and report/ if that left them empty; returns how
// many files it removed. Throws std::runtime_error naming a file it cannot remove.
std::size_t remove_run_files(const std::filesystem::path& directory);

// Lines to the terminal (stderr) and to log.txt alike; transient() only to a terminal.
class RunLog {
  public:
    explicit RunLog(const std::filesystem::path& path);
    void line(const std::string& text);       // terminal and file
    void file_only(const std::string& text);  // file only
    void transient(const std::string& text);  // a refreshed line on the terminal
    bool terminal() const { return terminal_; }

  private:
    std::ofstream file_;
    bool terminal_ = false;
    bool transient_shown_ = false;
};

}  // namespace cylpack::io
