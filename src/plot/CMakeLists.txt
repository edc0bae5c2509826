# A library opened with dlopen is asked for by the soname found here (e.g.
# libcairo.so.2), so the binary loads the major version it was built with:
# defines DEFINE="soname" for libstv when the library is found.
function(stv_dlopen_soname lib hints define)
  find_library(STV_${define}_PATH NAMES ${lib} HINTS ${hints})
  if(STV_${define}_PATH)
    get_filename_component(real "${STV_${define}_PATH}" REALPATH)
    get_filename_component(name "${real}" NAME)
    string(REGEX MATCH "^lib${lib}\\.so\\.[0-9]+" soname "${name}")
    if(soname)
      target_compile_definitions(libstv PRIVATE ${define}="${soname}")
    endif()
  endif()
endfunction()

# plot: figure spec, ticks, layout, text, geometry, GL renderer, PNG writer.
target_sources(libstv PRIVATE figure.c ticks.c layout.c layout_check.c text.c draw.c paint.c paint_gl.c paint_vec.c paint_svg.c paint_pdf.c cairo_lazy.c render.c render_vector.c png_palette.c png_deflate.c png_write.c png_simd.c)
target_link_libraries(libstv PUBLIC PkgConfig::PNG PkgConfig::DEFLATE PkgConfig::FREETYPE PkgConfig::FONTCONFIG ${CMAKE_DL_LIBS})
# Headers only: libcairo is opened with dlopen when a PDF is drawn (cairo_lazy.c),
# so no other command loads it and the libraries it pulls in.
target_include_directories(libstv PRIVATE ${CAIRO_INCLUDE_DIRS})
stv_dlopen_soname(cairo "${CAIRO_LIBRARY_DIRS}" STV_CAIRO_SONAME)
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
  stv_dlopen_soname(OSMesa "${OSMESA_LIBRARY_DIRS}" STV_OSMESA_SONAME)
endif()
