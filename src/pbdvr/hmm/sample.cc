#include "pbdvr/hmm/sample.h"
