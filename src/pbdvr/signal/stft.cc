#include "pbdvr/signal/stft.h"
