# The Python package `armtwin` (docs/python.md): the compiled part armtwin._core (pybind11) and the
# pure-Python readers, laid out in ${CMAKE_CURRENT_BINARY_DIR}/armtwin as they are installed, so
# PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR} imports the build's own.
# A sanitized module cannot load into a plain interpreter: not built with ARMTWIN_SANITIZE.
if(ARMTWIN_SANITIZE)
  return()
endif()

# Debian's interpreter, the one python3-numpy, python3-pytest and python3-pybind11 belong to (a
# pyenv or venv python3 earlier in PATH has none of them).
if(NOT DEFINED Python_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimisation (the static libraries are not LTO objects, and GCC 12's
# LTO pass warns falsely on std::string copies); stripped in Release as pybind11 would.
pybind11_add_module(armtwin_python MODULE NO_EXTRAS module.cpp py_run.cpp py_filters.cpp py_logs.cpp)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  pybind11_strip(armtwin_python)
endif()
target_link_libraries(armtwin_python PRIVATE armtwin::experiments_runner armtwin::experiments
                                             armtwin::firmware_fusion_file)
set(ARMTWIN_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR}/armtwin)
set_target_properties(armtwin_python PROPERTIES OUTPUT_NAME _core
                                                LIBRARY_OUTPUT_DIRECTORY ${ARMTWIN_PYTHON_DIR})
set(ARMTWIN_PYTHON_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "PYTHONPATH of the build's armtwin module")
set(ARMTWIN_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "The interpreter the armtwin module is built for")

# The static libraries linked into the module are compiled position-independent.
function(armtwin_python_pic target)
  if(NOT TARGET ${target})
    return()
  endif()
  get_target_property(real ${target} ALIASED_TARGET)
  if(real)
    set(target ${real})
  endif()
  get_property(seen GLOBAL PROPERTY ARMTWIN_PYTHON_PIC_SEEN)
  if(target IN_LIST seen)
    return()
  endif()
  set_property(GLOBAL APPEND PROPERTY ARMTWIN_PYTHON_PIC_SEEN ${target})
  get_target_property(imported ${target} IMPORTED)
  if(imported)
    return()
  endif()
  get_target_property(type ${target} TYPE)
  set(deps "")
  if(type STREQUAL "STATIC_LIBRARY" OR type STREQUAL "OBJECT_LIBRARY")
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    get_target_property(deps ${target} LINK_LIBRARIES)
  elseif(type STREQUAL "INTERFACE_LIBRARY")
    get_target_property(deps ${target} INTERFACE_LINK_LIBRARIES)
  endif()
  foreach(dep IN LISTS deps)
    armtwin_python_pic(${dep})
  endforeach()
endfunction()
foreach(lib armtwin::experiments_runner armtwin::experiments armtwin::firmware_fusion_file)
  armtwin_python_pic(${lib})
endforeach()

# The pure-Python part, copied beside the module on every build that changes it.
set(ARMTWIN_PYTHON_FILES armtwin/__init__.py armtwin/io.py)
set(copied "")
foreach(f IN LISTS ARMTWIN_PYTHON_FILES)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${CMAKE_CURRENT_BINARY_DIR}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND copied ${CMAKE_CURRENT_BINARY_DIR}/${f})
endforeach()
add_custom_target(armtwin_python_files ALL DEPENDS ${copied})
add_dependencies(armtwin_python armtwin_python_files)

# Where Debian's interpreter looks: /usr/lib/python3/dist-packages for the system's packages (a
# .deb), <prefix>/lib/python3.X/dist-packages elsewhere (/usr/local is on its path). Not
# CMAKE_INSTALL_LIBDIR: under /usr that is lib/<multiarch>, which python3 does not search.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(python_dir lib/python3/dist-packages)
else()
  set(python_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
endif()
set(ARMTWIN_PYTHON_INSTALL_DIR ${python_dir} CACHE STRING "Install directory of the armtwin Python package's parent, relative to the prefix")
install(TARGETS armtwin_python LIBRARY DESTINATION ${ARMTWIN_PYTHON_INSTALL_DIR}/armtwin)
install(FILES ${ARMTWIN_PYTHON_FILES} DESTINATION ${ARMTWIN_PYTHON_INSTALL_DIR}/armtwin)
