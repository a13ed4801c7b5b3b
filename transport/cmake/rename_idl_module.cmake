# cmake -DIN=<idl> -DOUT=<idl> -DMODULE=<name> -P rename_idl_module.cmake
# Copies the IDL with its outer module renamed, so fastddsgen's C++ classes do not collide with
# adaptarm::msg (the plain structs of messages.hpp) in one program.
file(READ "${IN}" idl)
string(REPLACE "module adaptarm {" "module ${MODULE} {" renamed "${idl}")
if(renamed STREQUAL idl)
  message(FATAL_ERROR "rename_idl_module: 'module adaptarm {' not found in ${IN}")
endif()
file(WRITE "${OUT}" "${renamed}")
