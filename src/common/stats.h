#pragma once

#include <vector>

namespace omninav {

// The middle value (the mean of the two middle ones for an even count); 0 for no values.
double median(std::vector<double> values);
// The same, NaN for no values: a report's cell that has no data, not a zero.
double median_or_nan(std::vector<double> values);
// Where the peak of three equally spaced samples lies between them: the vertex of the parabola
// through (-1, left), (0, centre), (1, right), in steps from the centre, within [-0.5, 0.5]; 0
// when the parabola has no maximum.
double parabola_peak_offset(double left, double centre, double right);

}  // namespace omninav
