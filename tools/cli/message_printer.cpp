// ToYaml is a template over message types; see message_printer_impl.hpp.
