// Cauchy's mean chord length; see shape_measures.h.
#include "core/scene/shape_measures.h"

namespace pivol {

double mean_chord_length(const Shape& shape) {
    if (shape.type == ShapeType::sphere) return 4.0 * shape.radius / 3.0;
    const double area = surface_area(shape.mesh);
    return area > 0.0 ? 4.0 * std::abs(signed_volume(shape.mesh)) / area : 0.0;
}

}  // namespace pivol
