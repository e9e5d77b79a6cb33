pbdvr_add_test(stats_test SOURCES descriptive_test.cc anova_test.cc regression_test.cc DEPS pbdvr_stats)
