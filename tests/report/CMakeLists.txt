# What people read (report/): progress output and summary tables, gnuplot pictures, statistics, HTML.
anfis_add_test(report_progress_test SOURCES progress_test.cc DEPS anfis_report)
anfis_add_test(report_plot_test SOURCES plot_test.cc DEPS anfis_report)
anfis_add_test(report_junit_test SOURCES junit_test.cc DEPS anfis_report)
anfis_add_test(report_statistics_test SOURCES statistics_test.cc DEPS anfis_report)
anfis_add_test(report_html_test SOURCES html_test.cc DEPS anfis_report anfis_test_support)
anfis_add_test(report_summary_plots_test SOURCES summary_plots_test.cc DEPS anfis_report anfis_test_support)
