# write_if_changed(PATH CONTENT): writes CONTENT to PATH unless PATH already holds exactly that, so
# the file's time stamp moves only when its content does (what make-style tools and Snakemake see).
function(write_if_changed path content)
  set(old "")
  if(EXISTS ${path})
    file(READ ${path} old)
  endif()
  if(NOT old STREQUAL content)
    file(WRITE ${path} "${content}")
  endif()
endfunction()
