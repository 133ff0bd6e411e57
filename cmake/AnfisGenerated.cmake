# Generated firmware code as a build step (codegen/emitter.h, `anfis emit`).
#
# anfis_generated_fdi(<name> SCALAR double|float NAMESPACE <ns> MODELS <dir> FDI <file>
#                     [PREFIX <file-prefix>])
#
# Runs the built `anfis emit` into ${CMAKE_CURRENT_BINARY_DIR}/<name>/ whenever the tool, one of
# the six observer models <dir>/x12.json ... x32.json or the FDI configuration changes, and adds a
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
