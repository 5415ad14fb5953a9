# The `sfrida` Python module (docs/python.md): pybind11, for Debian's python3.
# Use it with PYTHONPATH=build/python.
pybind11_add_module(sfrida_python sfrida_module.cpp)
set_target_properties(sfrida_python PROPERTIES OUTPUT_NAME sfrida)
target_link_libraries(sfrida_python PRIVATE sfrida_app_commands sfrida_app_plan sfrida::planner sfrida_warnings)
if(SFRIDA_WITH_TORCH)
  # The module opens the plug-in module, as the program does (sfrida.with_torch).
  target_compile_definitions(sfrida_python PRIVATE SFRIDA_HAS_TORCH)
  add_dependencies(sfrida_python sfrida_torch_plugin)
endif()
