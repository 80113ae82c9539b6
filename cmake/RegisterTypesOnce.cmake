# cmake -DFILE=<name>TypeObject.cxx -DNAME=<name> -P RegisterTypesOnce.cmake
#
# fastddsgen 2.x calls register<name>Types() from the constructor of every generated type, and
# that function adds every type object to the factory again (map look-ups and comparisons of
# type identifiers). At 1 kHz over several topics this showed up as several per cent of each
# component's CPU time in perf. This step renames the generated function and puts a
# register-once wrapper (a function-local static, initialised once and thread-safely) in its
# place, so the type objects stay available to dynamic-type tools at no per-sample cost.
file(READ "${FILE}" text)
set(header "void register${NAME}Types()\n{")
string(FIND "${text}" "${header}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${FILE}: no 'void register${NAME}Types()' to wrap; has fastddsgen changed?")
endif()
string(REPLACE "${header}" "static void register${NAME}TypesEveryTime()\n{" text "${text}")
string(APPEND text "
void register${NAME}Types()
{
    static const bool registered = (register${NAME}TypesEveryTime(), true);
    (void)registered;
}
")
file(WRITE "${FILE}" "${text}")
