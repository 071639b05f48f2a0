// The one definition of the series coefficients declared in special_tables.h
// (callers must not see their values; see the generator).
#define ZSWEEP_SPECIAL_TABLES_DEFINE
#include "integrate/special_tables.h"
