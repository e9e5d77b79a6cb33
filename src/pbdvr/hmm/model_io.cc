#include "pbdvr/hmm/model_io.h"
