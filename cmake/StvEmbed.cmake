# StvEmbed.cmake: compile text files from templates/ into libstv, so the files in
# the repository are the one source of truth and the binary runs from anywhere.
#
#   stv_embed(OUTPUT file.c [INDEX name] SYMBOLS sym1 path1 sym2 path2 ...)
#
# generates `const char sym[]` (the bytes plus a NUL) and `const size_t sym_len`
# for each file, regenerated whenever a file changes, and adds it to libstv.
# With INDEX, also `const char *const name_text[]`, `name_file[]` (base names)
# and `const size_t name_count`, for a folder of files read as a list.

set(STV_EMBED_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/StvEmbedRun.cmake)

function(stv_embed)
  cmake_parse_arguments(E "" "OUTPUT;INDEX" "SYMBOLS" ${ARGN})
  set(args "")
  set(deps "")
  list(LENGTH E_SYMBOLS n)
  math(EXPR last "${n} - 1")
  foreach(i RANGE 0 ${last} 2)
    math(EXPR j "${i} + 1")
    list(GET E_SYMBOLS ${i} sym)
    list(GET E_SYMBOLS ${j} path)
    list(APPEND args "${sym}=${path}")
    list(APPEND deps "${path}")
  endforeach()
  string(REPLACE ";" "|" joined "${args}")
  add_custom_command(OUTPUT ${E_OUTPUT}
    COMMAND ${CMAKE_COMMAND} "-DFILES=${joined}" "-DINDEX=${E_INDEX}" -DOUT=${E_OUTPUT}
            -P ${STV_EMBED_SCRIPT}
    DEPENDS ${deps} ${STV_EMBED_SCRIPT}
    COMMENT "Embedding ${deps}" VERBATIM)
  # libstv lives in the top folder, which cannot see a custom command of a
  # subfolder: a target here drives the generation before libstv compiles.
  get_filename_component(stem ${E_OUTPUT} NAME_WE)
  add_custom_target(stv_embed_${stem} DEPENDS ${E_OUTPUT})
  add_dependencies(libstv stv_embed_${stem})
  target_sources(libstv PRIVATE ${E_OUTPUT})
endfunction()
