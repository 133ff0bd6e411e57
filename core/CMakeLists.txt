# The host-side model, by concept (docs/architecture.md): model formats (model/), exchange
# formats (imex/), rig logs and tables (log/), the FDI configuration and host interpreter (fdi/),
# utilities (util/). One library; every source listed here.
anfis_add_library(anfis_core
  SOURCES
    src/util/atomic_file.cc
    src/util/error.cc
    src/util/json_cursor.cc
    src/util/number_format.cc
    src/util/random.cc
    src/util/subprocess.cc
    src/util/version.cc
    src/model/anfis_model.cc
    src/model/model_json.cc
    src/model/observer_data.cc
    src/model/observer_eval.cc
    src/imex/static_model.cc
    src/imex/fll_format.cc
    src/imex/fis_format.cc
    src/log/log.cc
    src/log/log_sidecar.cc
    src/log/table.cc
    src/fdi/fdi_config.cc
    src/fdi/fdi_observers.cc
  DEPS anfis_runtime nlohmann_json::nlohmann_json)
target_compile_definitions(anfis_core PRIVATE ANFIS_VERSION="${PROJECT_VERSION}")
