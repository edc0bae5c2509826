# plot: figure spec, ticks, layout, text, geometry, GL renderer, PNG writer.
target_sources(libstv PRIVATE figure.c ticks.c layout.c layout_check.c text.c draw.c paint.c paint_gl.c paint_vec.c paint_svg.c paint_pdf.c render.c render_vector.c png_palette.c png_deflate.c png_write.c png_simd.c)
target_link_libraries(libstv PUBLIC PkgConfig::PNG PkgConfig::DEFLATE PkgConfig::FREETYPE PkgConfig::FONTCONFIG PkgConfig::CAIRO)
# The GL context is the one backend-specific file (see plot.h, stv__gl_backend).
if(STV_GL_BACKEND STREQUAL "EGL")
  target_sources(libstv PRIVATE gl_context_egl.c)
  target_link_libraries(libstv PUBLIC PkgConfig::EGL PkgConfig::GLLIB)
else()
  # Headers only: libOSMesa is opened with dlopen on first use (gl_context_osmesa.c),
  # so commands that draw nothing never load it or LLVM.
  target_sources(libstv PRIVATE gl_context_osmesa.c)
  target_include_directories(libstv PRIVATE ${OSMESA_INCLUDE_DIRS})
  target_link_libraries(libstv PUBLIC ${CMAKE_DL_LIBS})
  find_library(STV_OSMESA_LIBRARY NAMES OSMesa HINTS ${OSMESA_LIBRARY_DIRS})
  if(STV_OSMESA_LIBRARY)
    get_filename_component(_osm_real "${STV_OSMESA_LIBRARY}" REALPATH)
    get_filename_component(_osm_name "${_osm_real}" NAME)
    string(REGEX MATCH "^libOSMesa\\.so\\.[0-9]+" _osm_soname "${_osm_name}")
    if(_osm_soname)
      target_compile_definitions(libstv PRIVATE STV_OSMESA_SONAME="${_osm_soname}")
    endif()
  endif()
endif()
