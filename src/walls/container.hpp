// The walls of each container shape ([container] shape in the config) and their names, as
// contacts.csv writes them.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "walls/wall.hpp"

namespace cylpack {

// periodic_box: the paper's box, periodic in x and y (the minimum image, not a wall), with the
// floor; box: the same box with four flat side walls at x = low.x, x = high.x, y = low.y and
// y = high.y, not periodic; tube: a vertical tube of the given inner diameter, its axis through
// the box's centre in x and y, on the floor, not periodic.
enum class ContainerShape : std::uint8_t { periodic_box, box, tube };

std::string_view container_shape_name(ContainerShape shape);  // "periodic_box", "box", "tube"
std::optional<ContainerShape> container_shape_from_name(std::string_view name);

// Whether x and y are periodic boundaries (the minimum image) in this container.
inline bool container_is_periodic(ContainerShape shape) {
    return shape == ContainerShape::periodic_box;
}

struct Container {
    std::vector<Wall> walls;         // in the order the engine visits them
    std::vector<std::string> names;  // of walls[k]: floor, x0, x1, y0, y1, tube
};

// The walls of the shape for the box from low to high (m, world; z from the floor up): the
// floor z = low.z first when `floor`, then x0, x1, y0, y1 for a closed box, or the tube of inner
// diameter tube_diameter (m).
Container make_container(ContainerShape shape, Vec3 low, Vec3 high, bool floor = true,
                         double tube_diameter = 0.0);

}  // namespace cylpack
