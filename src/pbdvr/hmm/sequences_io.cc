#include "pbdvr/hmm/sequences_io.h"
