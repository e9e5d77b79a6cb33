#include "pbdvr/signal/equalize.h"
