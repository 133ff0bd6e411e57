# Generated firmware code as a build step (`anfis emit`: codegen/emitter.h, model_emitter.h).
#
# anfis_generated_fdi(<name> SCALAR double|float NAMESPACE <ns> MODELS <dir> FDI <file>
#                     [PREFIX <file-prefix>])
#
# Runs the built `anfis emit` into ${CMAKE_CURRENT_BINARY_DIR}/<name>/ whenever the tool, one of
# the six observer models <dir>/x12.json ... x32.json, a one-step predictor <dir>/one-step/x*.json
# or the FDI configuration changes, and adds a
# STATIC library <name> that compiles the generated <prefix>fdi.cc the way firmware compiles it:
# every warning an error, no exceptions, no RTTI. Linking <name> gives the folder of the generated
# <prefix>fdi_tables.h as include directory and the runtime headers. The folder is also returned
# in <name>_GENERATED_DIR (parent scope).
function(anfis_generated_fdi name)
  cmake_parse_arguments(ARG "" "SCALAR;NAMESPACE;MODELS;FDI;PREFIX" "" ${ARGN})
  if(NOT ARG_SCALAR MATCHES "^(double|float)$")
    message(FATAL_ERROR "anfis_generated_fdi(${name}): SCALAR must be double or float")
  endif()
  foreach(required NAMESPACE MODELS FDI)
    if(NOT ARG_${required})
      message(FATAL_ERROR "anfis_generated_fdi(${name}): ${required} is required")
    endif()
  endforeach()
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "anfis_generated_fdi(${name}): unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()

  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${name})
  set(header ${dir}/${ARG_PREFIX}fdi_tables.h)
  set(source ${dir}/${ARG_PREFIX}fdi.cc)
  set(models)
  foreach(observer x12 x13 x21 x23 x31 x32)
    list(APPEND models ${ARG_MODELS}/${observer}.json)
  endforeach()
  # The one-step predictors a configuration may name (core/fdi/fdi_observers.h).
  file(GLOB predictors CONFIGURE_DEPENDS ${ARG_MODELS}/one-step/x*.json)
  list(APPEND models ${predictors})
  set(prefix_args)
  if(ARG_PREFIX)
    set(prefix_args --prefix ${ARG_PREFIX})
  endif()

  add_custom_command(
    OUTPUT ${header} ${source}
    COMMAND $<TARGET_FILE:anfis> emit --models ${ARG_MODELS} --fdi ${ARG_FDI} --out ${dir}
            --scalar ${ARG_SCALAR} --namespace ${ARG_NAMESPACE} ${prefix_args} --quiet
    DEPENDS anfis ${models} ${ARG_FDI}
    COMMENT "Generating the ${ARG_SCALAR} FDI code ${name} from ${ARG_MODELS}"
    VERBATIM)

  add_library(${name} STATIC ${source} ${header})
  target_include_directories(${name} PUBLIC ${dir})
  target_link_libraries(${name} PUBLIC anfis_runtime)
  target_compile_options(${name} PRIVATE ${ANFIS_WARNINGS} -Werror -fno-exceptions -fno-rtti)
  set(${name}_GENERATED_DIR ${dir} PARENT_SCOPE)
endfunction()

# anfis_generated_model(<name> MODEL <file> SCALAR double|float NAMESPACE <ns> [PREFIX <prefix>])
#
# Runs the built `anfis emit --model` into ${CMAKE_CURRENT_BINARY_DIR}/<name>/ whenever the tool
# or the model changes (codegen/model_emitter.h: one header, <prefix>model.h, with the constexpr
# tables and an inline Evaluate), and adds a STATIC library <name> whose one source includes that
# header and takes the addresses of Evaluate, so the header and the runtime templates it calls are
# compiled the way firmware compiles them: every warning an error, no exceptions, no RTTI.
# Linking <name> gives the folder as include directory and the runtime headers; the folder is
# also returned in <name>_GENERATED_DIR (parent scope).
function(anfis_generated_model name)
  cmake_parse_arguments(ARG "" "MODEL;SCALAR;NAMESPACE;PREFIX" "" ${ARGN})
  if(NOT ARG_SCALAR MATCHES "^(double|float)$")
    message(FATAL_ERROR "anfis_generated_model(${name}): SCALAR must be double or float")
  endif()
  foreach(required MODEL NAMESPACE)
    if(NOT ARG_${required})
      message(FATAL_ERROR "anfis_generated_model(${name}): ${required} is required")
    endif()
  endforeach()
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR
            "anfis_generated_model(${name}): unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()

  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${name})
  set(header ${dir}/${ARG_PREFIX}model.h)
  set(source ${dir}/${ARG_PREFIX}model_compiled.cc)
  set(prefix_args)
  if(ARG_PREFIX)
    set(prefix_args --prefix ${ARG_PREFIX})
  endif()

  add_custom_command(
    OUTPUT ${header}
    COMMAND $<TARGET_FILE:anfis> emit --model ${ARG_MODEL} --out ${dir} --scalar ${ARG_SCALAR}
            --namespace ${ARG_NAMESPACE} ${prefix_args} --quiet
    DEPENDS anfis ${ARG_MODEL}
    COMMENT "Generating the ${ARG_SCALAR} model code ${name} from ${ARG_MODEL}"
    VERBATIM)
  # The header is all there is; this source makes the compiler instantiate Evaluate (and the
  # runtime forward pass under it) with the firmware flags.
  file(GENERATE OUTPUT ${source} CONTENT
"// Compiles ${ARG_PREFIX}model.h with the firmware flags (cmake/AnfisGenerated.cmake).
#include \"${ARG_PREFIX}model.h\"

namespace ${ARG_NAMESPACE} {
// External linkage, so both overloads are emitted (and every warning of their code seen).
extern ::anfis::runtime::SugenoStatus (*const kCompiledEvaluate)(const Scalar*, Scalar*, Scalar*);
extern ::anfis::runtime::SugenoStatus (*const kCompiledEvaluateStack)(const Scalar*, Scalar*);
::anfis::runtime::SugenoStatus (*const kCompiledEvaluate)(const Scalar*, Scalar*, Scalar*) =
    &Evaluate;
::anfis::runtime::SugenoStatus (*const kCompiledEvaluateStack)(const Scalar*, Scalar*) = &Evaluate;
}  // namespace ${ARG_NAMESPACE}
")

  add_library(${name} STATIC ${source} ${header})
  target_include_directories(${name} PUBLIC ${dir})
  target_link_libraries(${name} PUBLIC anfis_runtime)
  target_compile_options(${name} PRIVATE ${ANFIS_WARNINGS} -Werror -fno-exceptions -fno-rtti)
  set(${name}_GENERATED_DIR ${dir} PARENT_SCOPE)
endfunction()
