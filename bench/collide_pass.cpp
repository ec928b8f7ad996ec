// One collide() pass over the touching pairs of a packing, for instruction counts (callgrind),
// which do not depend on the machine's load the way wall times do. Not a Google Benchmark: the
// count must cover a fixed amount of work. The pairs are found by brute force over the minimum
// image in the run's periodic x/y box and kept where they touch; only run_pass() is meant to be
// counted:
//   valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*run_pass*'
//       build/bench/collide_pass /tmp/default          (one command line)
// prints the pairs and a checksum of their depths and points (equal checksums: the same contacts).
#include <cstdio>
#include <exception>
#include <filesystem>
#include <vector>

#include "contact/cylinder_cylinder.hpp"
#include "io/config.hpp"
#include "io/run_reader.hpp"

namespace {

struct Pair {
    cylpack::Cylinder ci, cj;
    cylpack::Pose pi, pj;  // pj at the minimum image of x_j - x_i
};

__attribute__((noinline)) double run_pass(const std::vector<Pair>& pairs) {
    double checksum = 0.0;
    for (const Pair& p : pairs) {
        const cylpack::ContactGeometry g = cylpack::collide(p.ci, p.pi, p.cj, p.pj);
        checksum += g.overlap + g.point.x + g.point.y + g.point.z;
    }
    return checksum;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace cylpack;
    if (argc != 2) {
        std::fprintf(stderr,
                     "usage: %s RUN_DIR  (a run directory with config.toml and packing.csv)\n",
                     argv[0]);
        return 2;
    }
    try {
        const std::filesystem::path run(argv[1]);
        const Config config = load_config(run / "config.toml", {});
        const io::RunPacking packing = io::read_packing_csv(run / "packing.csv");
        const double width_x = config.box.width_x, width_y = config.box.width_y;
        std::vector<Pair> pairs;
        const std::size_t n = packing.poses.size();
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t j = i + 1; j < n; ++j) {
                Vec3 d = packing.poses[j].position - packing.poses[i].position;
                d.x -= width_x * std::round(d.x / width_x);
                d.y -= width_y * std::round(d.y / width_y);
                const double reach =
                    bounding_radius(packing.shapes[i]) + bounding_radius(packing.shapes[j]);
                if (norm_squared(d) > reach * reach) continue;
                Pose pj = packing.poses[j];
                pj.position = packing.poses[i].position + d;
                const Pair pair{packing.shapes[i], packing.shapes[j], packing.poses[i], pj};
                if (collide(pair.ci, pair.pi, pair.cj, pair.pj).touching) pairs.push_back(pair);
            }
        }
        const double checksum = run_pass(pairs);
        std::printf("%zu touching pairs, checksum %.17g\n", pairs.size(), checksum);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
        return 1;
    }
    return 0;
}
