#ifndef IMPROV_JSON_FIELD_H
#define IMPROV_JSON_FIELD_H
/* Inside the library only: the raw text of one top-level field of a JSON object (the reader of
   event.c, which the accessors of events use too). */

/* The value of field `field` of the NUL-terminated JSON object `object`, as written: *start at its
   first byte, *end just after its last. 0, or IMPROV_ENOTFOUND when the object lacks the field,
   IMPROV_EARGUMENT when it is not a well-formed object up to there. */
int improv__json_field(const char *object, const char *field, const char **start, const char **end);

#endif
