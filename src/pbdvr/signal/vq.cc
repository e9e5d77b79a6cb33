#include "pbdvr/signal/vq.h"
