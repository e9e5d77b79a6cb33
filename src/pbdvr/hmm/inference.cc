#include "pbdvr/hmm/inference.h"
