# filled in by the library's owner
