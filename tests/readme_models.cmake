# The README's model table is generated: `ibond models --markdown` must equal the text between the markers
# <!-- models:begin --> and <!-- models:end --> of README.md (scripts/update_readme_models rewrites it).
add_test(NAME readme.model_table
         COMMAND ${CMAKE_COMMAND} -DIBOND=$<TARGET_FILE:ibond> -DREADME=${CMAKE_SOURCE_DIR}/README.md
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/input/check_readme_models.cmake)
