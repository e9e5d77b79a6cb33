#include "pbdvr/hmm/train.h"
