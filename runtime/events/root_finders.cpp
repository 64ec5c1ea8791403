// The root finders' templates compiled once for the runtime's main scalar
// types; other types (__float128) instantiate them from the headers.
#include "runtime/events/find_root.hpp"

namespace taylorc::events {

template PolyRoots<double> poly_roots<double>(std::span<const double>, double, Direction);
template PolyRoots<long double> poly_roots<long double>(std::span<const long double>, long double, Direction);
template RootResult<double> poly_earliest_root<double>(std::span<const double>, double, Direction);
template RootResult<long double> poly_earliest_root<long double>(std::span<const long double>, long double, Direction);

}  // namespace taylorc::events
