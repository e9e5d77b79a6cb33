# Descriptive statistics, one-way ANOVA, least squares. Distributions come from Boost.Math.
pbdvr_add_library(stats SOURCES descriptive.cc anova.cc regression.cc DEPS pbdvr_core Boost::boost)
