#include "pbdvr/hmm/model.h"
