# The library's layers (one folder under src/ and one static library each), lowest first, and
# the layers each one builds on. A layer may include and link its own layers and, transitively,
# theirs, never a layer above: cmake/CheckLayers.cmake fails the configure step (and the
# `layers` test) on any #include that breaks this, and on a folder under src/ that is not here.
set(GRAINCAL_LAYERS numerics core io runner liggghts native evaluate analysis diagnosis study verify report)
set(GRAINCAL_LAYER_DEPS_numerics "")
set(GRAINCAL_LAYER_DEPS_core numerics)
set(GRAINCAL_LAYER_DEPS_io core)
set(GRAINCAL_LAYER_DEPS_runner core)
set(GRAINCAL_LAYER_DEPS_liggghts core runner)
set(GRAINCAL_LAYER_DEPS_native core)
set(GRAINCAL_LAYER_DEPS_evaluate liggghts native)
set(GRAINCAL_LAYER_DEPS_analysis core)
set(GRAINCAL_LAYER_DEPS_diagnosis analysis)
set(GRAINCAL_LAYER_DEPS_study diagnosis evaluate io)
set(GRAINCAL_LAYER_DEPS_verify analysis io liggghts native)
set(GRAINCAL_LAYER_DEPS_report study verify runner)

# GRAINCAL_LAYER_ALLOWED_<layer>: the layer itself and every layer it builds on, transitively.
foreach(layer IN LISTS GRAINCAL_LAYERS)
  set(allowed ${layer})
  foreach(dep IN LISTS GRAINCAL_LAYER_DEPS_${layer})
    list(FIND GRAINCAL_LAYERS ${dep} dep_index)
    list(FIND GRAINCAL_LAYERS ${layer} layer_index)
    if(dep_index LESS 0 OR NOT dep_index LESS layer_index)
      message(FATAL_ERROR "cmake/GraincalLayers.cmake: layer '${layer}' builds on '${dep}', which is not a layer below it")
    endif()
    list(APPEND allowed ${GRAINCAL_LAYER_ALLOWED_${dep}})
  endforeach()
  list(REMOVE_DUPLICATES allowed)
  set(GRAINCAL_LAYER_ALLOWED_${layer} ${allowed})
endforeach()
