// (being written: travel-time oracle)
#include "common/travel_oracle.h"
