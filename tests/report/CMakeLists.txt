pbdvr_add_test(report_test
  SOURCES table_test.cc index_test.cc study_tables_test.cc viewer_figure_test.cc
          status_names_test.cc experiment_settings_test.cc
  DEPS pbdvr_report pbdvr_viewer)
