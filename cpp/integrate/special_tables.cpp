// The one definition of the series coefficients declared in special_tables.h
// (callers must not see their values; see the generator).
#define ZSWEEP_SPECIAL_TABLES_DEFINE
#include "integrate/special_tables.h"

namespace zsweep {
namespace special {

// Not const: callers must not see these values either.
V2 seriesTier0Lanes[40];
namespace {
const bool kLanesSet = [] {
  for (int i = 0; i < 20; ++i)
    for (int l = 0; l < 2; ++l) seriesTier0Lanes[2 * i + l] = V2{seriesTier0Coef[i][l], seriesTier0Coef[i][l]};
  return true;
}();
}  // namespace

}  // namespace special
}  // namespace zsweep
