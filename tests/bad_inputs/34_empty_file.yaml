# expect: a scene must be a map of keys
# where: file-only
# nothing here
