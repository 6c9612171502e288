#pragma once

#include <vector>

namespace omninav {

// The middle value (the mean of the two middle ones for an even count); 0 for no values.
double median(std::vector<double> values);

}  // namespace omninav
