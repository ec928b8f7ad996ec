// The walls of each container shape (container.hpp).
#include "walls/container.hpp"

namespace cylpack {

std::string_view container_shape_name(ContainerShape shape) {
    switch (shape) {
        case ContainerShape::periodic_box:
            return "periodic_box";
        case ContainerShape::box:
            return "box";
        case ContainerShape::tube:
            return "tube";
    }
    return "periodic_box";
}

std::optional<ContainerShape> container_shape_from_name(std::string_view name) {
    for (ContainerShape shape :
         {ContainerShape::periodic_box, ContainerShape::box, ContainerShape::tube})
        if (container_shape_name(shape) == name) return shape;
    return std::nullopt;
}

Container make_container(ContainerShape shape, Vec3 low, Vec3 high, bool floor,
                         double tube_diameter) {
    Container container;
    const auto add = [&container](Vec3 point, Vec3 normal, const char* name) {
        Wall wall;
        wall.plane = Plane{point, normal};
        container.walls.push_back(wall);
        container.names.emplace_back(name);
    };
    if (floor) add(low, {0.0, 0.0, 1.0}, "floor");
    if (shape == ContainerShape::box) {
        add(low, {1.0, 0.0, 0.0}, "x0");
        add(high, {-1.0, 0.0, 0.0}, "x1");
        add(low, {0.0, 1.0, 0.0}, "y0");
        add(high, {0.0, -1.0, 0.0}, "y1");
    }
    if (shape == ContainerShape::tube) {
        Wall tube;
        tube.shape = WallShape::tube;
        tube.tube = Tube{0.5 * (low.x + high.x), 0.5 * (low.y + high.y), 0.5 * tube_diameter};
        container.walls.push_back(tube);
        container.names.emplace_back("tube");
    }
    return container;
}

}  // namespace cylpack
