# Particle snapshots through the binary (tests/check_snapshots.py): the .vtp files and snapshots.pvd of
# cases/titania_pin_short.toml, read back by an XML parser and checked against force_displacement.csv and
# final_particles.csv, and the removal of an earlier run's snapshots.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME snapshots.titania_pin_short
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_snapshots.py $<TARGET_FILE:ibond>
                 ${CMAKE_SOURCE_DIR}/cases/titania_pin_short.toml ${CMAKE_CURRENT_BINARY_DIR}/snapshots_out)
set_tests_properties(snapshots.titania_pin_short PROPERTIES LABELS snapshots TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "check_snapshots: OK")
