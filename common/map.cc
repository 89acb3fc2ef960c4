// (being written: map loading)
#include "common/map.h"
