#include "pbdvr/signal/spectral_symbols.h"
