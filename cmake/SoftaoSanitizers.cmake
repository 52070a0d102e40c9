# -DSOFTAO_SANITIZE=address,undefined (or thread) instruments every target.
set(SOFTAO_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list (address,undefined | thread)")
if(SOFTAO_SANITIZE)
  add_compile_options(-fsanitize=${SOFTAO_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SOFTAO_SANITIZE})
endif()
