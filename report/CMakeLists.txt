# What people read: pictures with gnuplot, progress output and summary tables, JUnit XML and
# Markdown (docs/architecture.md).
anfis_add_library(anfis_report
  SOURCES
    src/html.cc
    src/junit.cc
    src/plot.cc
    src/progress.cc
    src/statistics.cc
    src/summary_plots.cc
  DEPS anfis_core)
