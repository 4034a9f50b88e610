/* Reading one field of an event: a small scanner over the top level of a JSON object, which
 * never reads past the text's NUL, never recurses, and takes any bytes (events come from the
 * network). */
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "improv/client.h"
#include "json_field.h"

static const char *skip_space(const char *p) {
  while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
  return p;
}

static int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

static bool read_hex4(const char *p, uint32_t *out) {
  uint32_t code = 0;
  for (int k = 0; k < 4; ++k) {
    int d = hex_digit(p[k]); /* stops at the NUL: -1 */
    if (d < 0) return false;
    code = code * 16 + (uint32_t)d;
  }
  *out = code;
  return true;
}

/* Appends code point `code` as UTF-8 to out[*at] (room permitting: `*length` counts it anyway). */
static void put_utf8(uint32_t code, char *out, size_t size, size_t *at) {
  unsigned char bytes[4];
  size_t n;
  if (code < 0x80) {
    bytes[0] = (unsigned char)code, n = 1;
  } else if (code < 0x800) {
    bytes[0] = (unsigned char)(0xC0 | (code >> 6)), bytes[1] = (unsigned char)(0x80 | (code & 63));
    n = 2;
  } else if (code < 0x10000) {
    bytes[0] = (unsigned char)(0xE0 | (code >> 12));
    bytes[1] = (unsigned char)(0x80 | ((code >> 6) & 63));
    bytes[2] = (unsigned char)(0x80 | (code & 63));
    n = 3;
  } else {
    bytes[0] = (unsigned char)(0xF0 | (code >> 18));
    bytes[1] = (unsigned char)(0x80 | ((code >> 12) & 63));
    bytes[2] = (unsigned char)(0x80 | ((code >> 6) & 63));
    bytes[3] = (unsigned char)(0x80 | (code & 63));
    n = 4;
  }
  for (size_t i = 0; i < n; ++i, ++*at) {
    if (out && *at + 1 < size) out[*at] = (char)bytes[i];
  }
}

/* The string whose opening quote is at p: its unescaped bytes into out (when not NULL, as many
   as fit with a NUL), their count into *length; returns what follows its closing quote, or
   NULL when it is not a well-formed string. */
static const char *read_string(const char *p, char *out, size_t size, size_t *length) {
  size_t at = 0;
  for (++p; *p != '"'; ++p) {
    if (*p == '\0' || (unsigned char)*p < 0x20) return NULL;
    if (*p != '\\') {
      if (out && at + 1 < size) out[at] = *p;
      ++at;
      continue;
    }
    ++p;
    uint32_t code;
    switch (*p) {
      case '"':
      case '\\':
      case '/':
        code = (unsigned char)*p;
        break;
      case 'b':
        code = '\b';
        break;
      case 'f':
        code = '\f';
        break;
      case 'n':
        code = '\n';
        break;
      case 'r':
        code = '\r';
        break;
      case 't':
        code = '\t';
        break;
      case 'u':
        if (!read_hex4(p + 1, &code)) return NULL;
        p += 4;
        if (code >= 0xD800 && code <= 0xDBFF) { /* a surrogate pair */
          uint32_t low;
          if (p[1] != '\\' || p[2] != 'u' || !read_hex4(p + 3, &low) || low < 0xDC00 ||
              low > 0xDFFF) {
            return NULL;
          }
          p += 6;
          code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
        } else if (code >= 0xDC00 && code <= 0xDFFF) {
          return NULL;
        }
        break;
      default:
        return NULL;
    }
    put_utf8(code, out, size, &at);
  }
  if (out && size > 0) out[at < size ? at : size - 1] = '\0';
  *length = at;
  return p + 1;
}

/* Skips the value at p (any JSON value, nested to any depth, without recursion); returns what
   follows it, or NULL when it is malformed. */
static const char *skip_value(const char *p) {
  size_t depth = 0;
  do {
    p = skip_space(p);
    if (*p == '"') {
      size_t ignored;
      if (!(p = read_string(p, NULL, 0, &ignored))) return NULL;
    } else if (*p == '{' || *p == '[') {
      ++depth, ++p;
      continue;
    } else if (*p == '}' || *p == ']') {
      if (depth == 0) return NULL;
      --depth, ++p;
    } else if (*p == ',' || *p == ':') {
      if (depth == 0) return NULL;
      ++p;
      continue;
    } else {
      const char *start = p;
      while (*p && strchr("+-.0123456789eEtruefalsn", *p)) ++p;
      if (p == start) return NULL;
    }
    /* Inside a container, what follows a value is a comma, a colon or its end. */
    if (depth > 0) {
      p = skip_space(p);
      if (*p == ',' || *p == ':') ++p;
    }
  } while (depth > 0);
  return p;
}

/* The value of top-level field `field` of the object `event`: where it starts, or NULL. */
static const char *find_field(const char *event, const char *field, int *error) {
  const char *p = skip_space(event);
  *error = IMPROV_EARGUMENT;
  if (*p != '{') return NULL;
  p = skip_space(p + 1);
  const size_t wanted = strlen(field);
  if (*p == '}') {
    *error = IMPROV_ENOTFOUND;
    return NULL;
  }
  for (;;) {
    if (*p != '"') return NULL;
    const char *name = p + 1;
    size_t length;
    const char *after = read_string(p, NULL, 0, &length);
    if (!after) return NULL;
    /* Compared as written: field names of the trace need no escapes. */
    const bool match = (size_t)(after - 1 - name) == wanted && memcmp(name, field, wanted) == 0;
    p = skip_space(after);
    if (*p != ':') return NULL;
    p = skip_space(p + 1);
    if (match) return p;
    if (!(p = skip_value(p))) return NULL;
    p = skip_space(p);
    if (*p == '}') {
      *error = IMPROV_ENOTFOUND;
      return NULL;
    }
    if (*p != ',') return NULL;
    p = skip_space(p + 1);
  }
}

int improv__json_field(const char *object, const char *field, const char **start,
                       const char **end) {
  int error;
  const char *value = find_field(object, field, &error);
  if (!value) return error;
  const char *after = skip_value(value);
  if (!after) return IMPROV_EARGUMENT;
  *start = value;
  *end = after;
  return 0;
}

int improv_event_text(const char *event, const char *field, char *buffer, size_t size) {
  if (!event || !field || !buffer || size == 0) return IMPROV_EARGUMENT;
  int error;
  const char *value = find_field(event, field, &error);
  if (!value) return error;
  if (*value != '"') return IMPROV_ENOTFOUND; /* there, but not a text */
  size_t length;
  if (!read_string(value, buffer, size, &length)) return IMPROV_EARGUMENT;
  if (length >= size) return IMPROV_EBUFFER;
  if (length > 0x7fffffff) return IMPROV_EARGUMENT;
  return (int)length;
}

int improv_event_number(const char *event, const char *field, double *number) {
  if (!event || !field || !number) return IMPROV_EARGUMENT;
  int error;
  const char *value = find_field(event, field, &error);
  if (!value) return error;
  char digits[64];
  size_t n = 0;
  while (n + 1 < sizeof digits && value[n] && strchr("+-.0123456789eE", value[n])) {
    digits[n] = value[n];
    ++n;
  }
  digits[n] = '\0';
  if (n == 0) return IMPROV_ENOTFOUND; /* there, but not a number */
  char *end;
  double parsed = strtod(digits, &end);
  if (*end != '\0') return IMPROV_EARGUMENT;
  *number = parsed;
  return 0;
}
