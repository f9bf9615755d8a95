# The one messages library: generated C types (idlc), their reflection, and the topic registry.
# idlc_generate() makes an INTERFACE target whose .c files would be compiled into every consumer;
# linking it PRIVATE into this static library keeps exactly one copy of each type descriptor.
set(DELTA_IDL_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/common.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/sensors.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/state.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/commands.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/system.idl)

idlc_generate(TARGET delta_idl_gen FILES ${DELTA_IDL_FILES} DEFAULT_EXTENSIBILITY final)

set(REFLECT_DIR ${CMAKE_CURRENT_BINARY_DIR}/reflect/delta/msg)
add_custom_command(
  OUTPUT ${REFLECT_DIR}/reflect.hpp
  COMMAND ${CMAKE_COMMAND} -E make_directory ${REFLECT_DIR}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen_reflect.py ${REFLECT_DIR}/reflect.hpp ${DELTA_IDL_FILES}
  DEPENDS ${DELTA_IDL_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/gen_reflect.py
  COMMENT "Generating IDL reflection")

set(IDL_TEXT_CPP ${CMAKE_CURRENT_BINARY_DIR}/idl_text.cpp)
add_custom_command(
  OUTPUT ${IDL_TEXT_CPP}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen_idl_text.py ${IDL_TEXT_CPP} ${DELTA_IDL_FILES}
  DEPENDS ${DELTA_IDL_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/gen_idl_text.py
  COMMENT "Embedding the IDL text (MCAP schemas)")

add_library(delta_msgs STATIC src/topics.cpp ${REFLECT_DIR}/reflect.hpp ${IDL_TEXT_CPP})
target_link_libraries(delta_msgs PRIVATE delta_idl_gen PUBLIC CycloneDDS::ddsc)
target_include_directories(delta_msgs PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_BINARY_DIR}
  ${CMAKE_CURRENT_BINARY_DIR}/reflect)
set_target_properties(delta_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
