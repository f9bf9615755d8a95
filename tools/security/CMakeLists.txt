# DDS Security of a deployment (delta security init): the CA and identities through OpenSSL's
# library, the governance and permissions documents from the topic registry.
add_library(delta_security STATIC pki.cpp security_documents.cpp security_init.cpp)
target_include_directories(delta_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(delta_security PUBLIC delta_runtime delta_msgs PRIVATE OpenSSL::Crypto)

delta_add_gtest(security_tests LABEL unit
  SOURCES test/security_test.cpp
  LIBS delta_security)
