#pragma once

#include <vector>

namespace omninav {

// The middle value (the mean of the two middle ones for an even count); 0 for no values.
double median(std::vector<double> values);
// The same, NaN for no values: a report's cell that has no data, not a zero.
double median_or_nan(std::vector<double> values);

}  // namespace omninav
