// NearMinima: the directions where collide()'s directional overlap came close to its lowest value,
// which the energy-consistent contact (smoothed_contact.hpp) asks collide() to keep, so that its
// own minimisation starts in every basin that can hold the lowest minimum.
#pragma once

#include "geometry/vec.hpp"

namespace cylpack {

// Directions where f came within a margin of its lowest value, one per cluster (the lowest of
// directions within cluster_cosine of each other): the starts from which the energy-consistent
// contact looks for the lowest minimum of its smoothed overlap (contact/smoothed_contact.hpp).
struct NearMinima {
    static constexpr int capacity = 8;
    static constexpr double cluster_cosine = 0.9995;  // 1.8 degrees
    double fraction = 0.0;  // record f <= lowest + fraction * max(lowest, 0)
    int count = 0;
    Vec3 normal[capacity];
    double value[capacity];

    CYLPACK_HD double level(double lowest) const {
        return lowest + fraction * (lowest > 0.0 ? lowest : 0.0);
    }
    CYLPACK_HD void record(Vec3 n, double f, double lowest) {
        if (!(f <= level(lowest))) return;
        for (int k = 0; k < count; ++k) {
            if (dot(normal[k], n) >= cluster_cosine) {
                if (f < value[k]) {
                    normal[k] = n;
                    value[k] = f;
                }
                return;
            }
        }
        int slot = count;
        if (count == capacity) {  // replace the highest, if this is lower
            slot = 0;
            for (int k = 1; k < count; ++k)
                if (value[k] > value[slot]) slot = k;
            if (!(f < value[slot])) return;
        } else {
            ++count;
        }
        normal[slot] = n;
        value[slot] = f;
    }
};

}  // namespace cylpack
