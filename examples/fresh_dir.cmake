# Empties the scratch directory DIR of an example before its test runs (cmake -DDIR=... -P):
# an example that resumes its own campaigns must not meet the files of an older build.
file(REMOVE_RECURSE "${DIR}")
file(MAKE_DIRECTORY "${DIR}")
