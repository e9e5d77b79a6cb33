#include "pbdvr/signal/distance_filter.h"
