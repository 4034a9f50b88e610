/* The Improv client library over nats.c: the subjects and keys of docs/NETWORK.md, nothing else
 * of Improv. */
#include "improv/client.h"

#include <nats/nats.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "json_field.h"

#define MAX_STAGE 64                                /* a stage's name, in bytes */
#define MAX_NAME 1024                               /* an actor's or a property's name, in bytes */
#define MAX_SUBJECT (MAX_STAGE + 3 * MAX_NAME + 32) /* a subject: a stage, an encoded name */
#define DEFAULT_TIMEOUT_MS 2000                     /* connecting, and each directive's answer */
#define MAX_TIMEOUT_MS 600000                       /* any wait: ten minutes */

struct improv_client {
  natsConnection *connection;
  natsSubscription *events;
  natsSubscription *handled; /* improv_on_event's */
  improv_event_handler handler;
  void *user;
  char events_subject[MAX_SUBJECT];
  jsCtx *jetstream;
  kvStore *bucket;
  natsMsg *kept;                 /* an event a buffer was too small for */
  natsSubscription *replies;     /* the stage's answers to directives: INBOX.* */
  char reply_prefix[64];         /* INBOX */
  unsigned long long directives; /* sent so far: the last one's answer comes to INBOX.N */
  char stage[MAX_STAGE + 1];
  int timeout_ms;
  char error[1024];
};

static const char kNoClient[] =
    "no client (improv_connect was given nowhere to put one, or ran out of memory)";

/* --- errors ----------------------------------------------------------------------------------- */

static int fail(improv_client *client, int code, const char *format, ...) {
  if (client) {
    va_list args;
    va_start(args, format);
    vsnprintf(client->error, sizeof client->error, format, args);
    va_end(args);
  }
  return code;
}

/* An error of nats.c, as a code and its text. */
static int fail_nats(improv_client *client, natsStatus status, const char *doing) {
  const char *text = nats_GetLastError(NULL);
  if (!text || !*text) text = natsStatus_GetText(status);
  switch (status) {
    case NATS_NO_SERVER:
    case NATS_CONNECTION_CLOSED:
    case NATS_CONNECTION_DISCONNECTED:
    case NATS_STALE_CONNECTION:
    case NATS_IO_ERROR:
    case NATS_SECURE_CONNECTION_REQUIRED:
    case NATS_SECURE_CONNECTION_WANTED: /* tls:// to a server without TLS */
    case NATS_SSL_ERROR:                /* the server's certificate is not trusted, say */
      return fail(client, IMPROV_ECONNECT, "%s: cannot reach the NATS server: %s", doing, text);
    case NATS_NOT_PERMITTED:
    case NATS_CONNECTION_AUTH_FAILED:
      return fail(client, IMPROV_EDENIED, "%s: not permitted: %s", doing, text);
    case NATS_TIMEOUT:
      return fail(client, IMPROV_ETIMEOUT, "%s: no answer in time", doing);
    case NATS_NO_MEMORY:
      return fail(client, IMPROV_EMEMORY, "%s: out of memory", doing);
    default:
      return fail(client, IMPROV_EOTHER, "%s: %s", doing, text);
  }
}

/* --- names ------------------------------------------------------------------------------------ */

/* The bytes a stage's name, a subject token or a key part keeps as they are (docs/NETWORK.md). */
static bool plain_byte(unsigned char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
         c == '_';
}

/* A name as a subject token the way a stage's name and an actor's events subject spell it
   (docs/NETWORK.md, "Names"): plain bytes as they are, every other byte '_'. False when it is
   empty or does not fit `size`. */
static bool subject_token(const char *name, char *out, size_t size) {
  size_t n = name ? strlen(name) : 0;
  if (n == 0 || n >= size) return false;
  for (size_t i = 0; i < n; ++i) out[i] = plain_byte((unsigned char)name[i]) ? name[i] : '_';
  out[n] = '\0';
  return true;
}

/* A name as one subject token or key part (docs/NETWORK.md, "Names"): letters, digits, '-' and
   '_' as they are, every other byte as '=' and two upper-case hex digits. False when it does
   not fit `size`. */
static bool encode_name(const char *name, char *out, size_t size) {
  static const char hex[] = "0123456789ABCDEF";
  size_t at = 0;
  for (const unsigned char *p = (const unsigned char *)name; *p; ++p) {
    unsigned char c = *p;
    bool plain = plain_byte(c);
    size_t need = plain ? 1 : 3;
    if (at + need >= size) return false;
    if (plain) {
      out[at++] = (char)c;
    } else {
      out[at++] = '=';
      out[at++] = hex[c >> 4];
      out[at++] = hex[c & 15];
    }
  }
  out[at] = '\0';
  return at > 0;
}

/* --- the stage's answer ----------------------------------------------------------------------- */

/* Whether the text is valid UTF-8 (no overlongs, no surrogates, nothing past U+10FFFF). */
static bool utf8(const unsigned char *s, size_t n) {
  for (size_t i = 0; i < n;) {
    unsigned char c = s[i];
    size_t len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (len == 0 || i + len > n) return false;
    uint32_t code = len == 1 ? c : c & (0x7F >> len);
    for (size_t k = 1; k < len; ++k) {
      if ((s[i + k] & 0xC0) != 0x80) return false;
      code = (code << 6) | (s[i + k] & 0x3F);
    }
    static const uint32_t least[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < least[len] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return false;
    i += len;
  }
  return true;
}

/* Reads the JSON string that starts at s (after its opening quote), unescaped, into out (at
   most size - 1 bytes, then cut). False when it is not a well-formed string. */
static bool json_string(const char *s, const char *end, char *out, size_t size) {
  size_t at = 0;
  while (s < end && *s != '"') {
    char c = *s++;
    if (c == '\\') {
      if (s >= end) return false;
      char e = *s++;
      unsigned code = 0;
      switch (e) {
        case 'n':
          c = '\n';
          break;
        case 't':
          c = '\t';
          break;
        case 'r':
          c = '\r';
          break;
        case 'b':
          c = '\b';
          break;
        case 'f':
          c = '\f';
          break;
        case '"':
        case '\\':
        case '/':
          c = e;
          break;
        case 'u':
          if (end - s < 4) return false;
          for (int k = 0; k < 4; ++k) {
            char h = *s++;
            code = code * 16 + (unsigned)(h >= '0' && h <= '9'   ? h - '0'
                                          : h >= 'a' && h <= 'f' ? h - 'a' + 10
                                          : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                                                 : 99);
            if (code > 0xFFFF) return false;
          }
          /* Outside ASCII (rare in a message): a '?' keeps the text readable. */
          c = code < 0x80 ? (char)code : '?';
          break;
        default:
          return false;
      }
    }
    if (at + 1 < size) out[at++] = c;
  }
  out[at] = '\0';
  return s < end;
}

/* The stage's reply to a directive (docs/NETWORK.md): {"ok":true} or
   {"ok":false,"error":"MESSAGE"}. */
static int read_reply(improv_client *client, const char *data, int length) {
  const char *end = data + length;
  /* {"ok":true}, perhaps with more fields after it. */
  static const char ok[] = "{\"ok\":true";
  if ((size_t)length > sizeof ok - 1 && memcmp(data, ok, sizeof ok - 1) == 0 &&
      (data[sizeof ok - 1] == '}' || data[sizeof ok - 1] == ',')) {
    return 0;
  }
  static const char error[] = "\"error\":\"";
  for (const char *p = data; p + sizeof error - 1 <= end; ++p) {
    if (memcmp(p, error, sizeof error - 1) != 0) continue;
    char message[sizeof client->error];
    if (json_string(p + sizeof error - 1, end, message, sizeof message)) {
      return fail(client, IMPROV_EREFUSED, "%s", message);
    }
    break;
  }
  return fail(client, IMPROV_EOTHER, "the stage gave an answer this library cannot read");
}

/* --- the API ---------------------------------------------------------------------------------- */

void improv_options_init(improv_options *options) {
  if (options) memset(options, 0, sizeof *options);
}

int improv_connect(const char *url, const char *stage, improv_client **client) {
  improv_options options;
  improv_options_init(&options);
  options.url = url;
  options.stage = stage;
  return improv_connect_with(&options, client);
}

/* The user and password of a credentials file of `improv creds` (docs/NETWORK.md, "Security"):
   comment lines (#), `user: NAME` and `password: WORDS`. False when the file is not one (a
   NATS .creds file, say) or cannot be read. */
static bool improv_credentials(const char *path, char *user, char *password, size_t size) {
  FILE *file = fopen(path, "r");
  if (!file) return false;
  char line[512];
  bool ok = true;
  user[0] = password[0] = '\0';
  while (ok && fgets(line, sizeof line, file)) {
    line[strcspn(line, "\r\n")] = '\0';
    if (line[0] == '\0' || line[0] == '#') continue;
    char *into = strncmp(line, "user:", 5) == 0       ? user
                 : strncmp(line, "password:", 9) == 0 ? password
                                                      : NULL;
    if (!into) {
      ok = false;
      break;
    }
    const char *value = line + (into == user ? 5 : 9);
    while (*value == ' ') ++value;
    ok = strlen(value) < size;
    if (ok) strcpy(into, value);
  }
  fclose(file);
  return ok && user[0] && password[0];
}

/* Whether any server of the comma-separated URL list is a tls:// one: then the connection must be
   TLS, or fail (nats.c would otherwise go in plain text to a server that does not ask for TLS). */
static bool wants_tls(const char *urls) {
  for (const char *p = urls; *p;) {
    while (*p == ' ') ++p;
    if (strncasecmp(p, "tls://", 6) == 0) return true;
    const char *comma = strchr(p, ',');
    if (!comma) break;
    p = comma + 1;
  }
  return false;
}

static int open_connection(improv_client *c, const improv_options *o) {
  natsOptions *options = NULL;
  natsStatus s = natsOptions_Create(&options);
  const char *url = o->url && *o->url ? o->url : "nats://127.0.0.1:4222";
  if (s == NATS_OK) s = natsOptions_SetURL(options, url);
  if (s == NATS_OK && wants_tls(url)) s = natsOptions_SetSecure(options, true);
  if (s == NATS_OK) s = natsOptions_SetTimeout(options, c->timeout_ms);
  if (s == NATS_OK) s = natsOptions_SetName(options, "improv-client");
  if (s == NATS_OK) s = natsOptions_SetSendAsap(options, true);
  /* Reconnect for a while when the server restarts; a request in the meantime fails at once. */
  if (s == NATS_OK) s = natsOptions_SetMaxReconnect(options, 60);
  char user[256], password[256];
  if (s == NATS_OK && o->credentials_file) {
    /* A file of `improv creds` holds a user and password; any other is a NATS .creds file. */
    if (improv_credentials(o->credentials_file, user, password, sizeof user)) {
      s = natsOptions_SetUserInfo(options, user, password);
    } else {
      s = natsOptions_SetUserCredentialsFromFiles(options, o->credentials_file, NULL);
    }
  }
  if (s == NATS_OK && o->user) s = natsOptions_SetUserInfo(options, o->user, o->password);
  if (s == NATS_OK && o->token) s = natsOptions_SetToken(options, o->token);
  if (s == NATS_OK) s = natsConnection_Connect(&c->connection, options);
  natsOptions_Destroy(options);
  if (s != NATS_OK) {
    if (s == NATS_NO_SERVER) {
      return fail(c, IMPROV_ECONNECT,
                  "no NATS server answers at %s (is the stage's server running?)", url);
    }
    return fail_nats(c, s, "connecting"); /* a server answered, and refused: its words */
  }
  return 0;
}

int improv_connect_with(const improv_options *o, improv_client **client) {
  if (!client) return IMPROV_EARGUMENT; /* nowhere to hand the client, or its error */
  *client = NULL;
  improv_client *c = calloc(1, sizeof *c);
  if (!c) return IMPROV_EMEMORY;
  *client = c;
  c->timeout_ms = DEFAULT_TIMEOUT_MS;
  if (!o) return fail(c, IMPROV_EARGUMENT, "no options");
  if (o->timeout_ms < 0 || o->timeout_ms > MAX_TIMEOUT_MS) {
    return fail(c, IMPROV_EARGUMENT, "a timeout must be 0 to %d ms", MAX_TIMEOUT_MS);
  }
  if (o->timeout_ms > 0) c->timeout_ms = o->timeout_ms;
  if (!subject_token(o->stage, c->stage, sizeof c->stage)) {
    return fail(c, IMPROV_EARGUMENT, "a stage's name is 1 to %d bytes (docs/NETWORK.md)",
                MAX_STAGE);
  }
  char actor[MAX_NAME + 1] = ">";
  if (o->actor && (strlen(o->actor) > MAX_NAME || !subject_token(o->actor, actor, sizeof actor))) {
    return fail(c, IMPROV_EARGUMENT, "an actor's name is 1 to %d bytes", MAX_NAME);
  }
  int code = open_connection(c, o);
  if (code != 0) return code;
  snprintf(c->events_subject, sizeof c->events_subject, "improv.%s.events.%s", c->stage, actor);
  natsStatus s = natsConnection_SubscribeSync(&c->events, c->connection, c->events_subject);
  /* Keep up to 64k events (64 MB) for a program that reads slowly; past that, new ones are
     dropped, and improv_receive says so once (IMPROV_ESLOW). */
  if (s == NATS_OK) s = natsSubscription_SetPendingLimits(c->events, 65536, 64 << 20);
  if (s == NATS_OK) s = natsConnection_FlushTimeout(c->connection, c->timeout_ms);
  if (s != NATS_OK) return fail_nats(c, s, "listening to the stage");
  return 0;
}

/* Whether the server has refused this user's publishes to SUBJECT: nats.c keeps the latest
   refusal (`Permissions Violation for Publish to "SUBJECT"`) as the connection's error. */
static bool refused(improv_client *c, const char *subject) {
  const char *text = NULL;
  if (natsConnection_GetLastError(c->connection, &text) != NATS_NOT_PERMITTED || !text)
    return false;
  char quoted[MAX_SUBJECT + 2];
  snprintf(quoted, sizeof quoted, "\"%s\"", subject);
  return strstr(text, "Publish") && strstr(text, quoted);
}

/* Sends DATA to SUBJECT as a request and waits for its answer, at most the client's timeout.
   Not nats.c's request, which would wait out its timeout when the server refuses the subject:
   the server reads a publish before the PING of the flush that follows it, so once the flush
   is answered a refusal has come too, and the directive fails at once (IMPROV_EDENIED). */
static int request(improv_client *c, const char *subject, const char *data, size_t n,
                   natsMsg **reply) {
  natsStatus s = NATS_OK;
  if (!c->replies) {
    natsInbox *inbox = NULL;
    char pattern[sizeof c->reply_prefix + 2];
    s = natsInbox_Create(&inbox);
    if (s == NATS_OK) {
      snprintf(c->reply_prefix, sizeof c->reply_prefix, "%s", (const char *)inbox);
      snprintf(pattern, sizeof pattern, "%s.*", c->reply_prefix);
      s = natsConnection_SubscribeSync(&c->replies, c->connection, pattern);
    }
    natsInbox_Destroy(inbox);
    if (s != NATS_OK) return fail_nats(c, s, "sending a directive");
  }
  char reply_subject[sizeof c->reply_prefix + 24];
  snprintf(reply_subject, sizeof reply_subject, "%s.%llu", c->reply_prefix, ++c->directives);
  const int64_t deadline = nats_Now() + c->timeout_ms;
  s = natsConnection_PublishRequest(c->connection, subject, reply_subject, data, (int)n);
  if (s == NATS_OK) s = natsConnection_FlushTimeout(c->connection, c->timeout_ms);
  if (s == NATS_OK && refused(c, subject)) {
    return fail(c, IMPROV_EDENIED,
                "permission denied: the server refuses this user's directives to stage %s "
                "(its credentials do not allow %s)",
                c->stage, subject);
  }
  while (s == NATS_OK) {
    int64_t left = deadline - nats_Now();
    if (left <= 0) {
      s = NATS_TIMEOUT;
      break;
    }
    natsMsg *message = NULL;
    s = natsSubscription_NextMsg(&message, c->replies, left);
    if (s != NATS_OK) break;
    /* A late answer to an earlier directive that timed out is not this one's. */
    if (strcmp(natsMsg_GetSubject(message), reply_subject) != 0) {
      natsMsg_Destroy(message);
      continue;
    }
    if (natsMsg_IsNoResponders(message)) {
      natsMsg_Destroy(message);
      s = NATS_NO_RESPONDERS;
      break;
    }
    *reply = message;
    return 0;
  }
  if (s == NATS_NO_RESPONDERS) {
    return fail(c, IMPROV_ENOSTAGE, "no node of stage %s is running", c->stage);
  }
  if (s == NATS_TIMEOUT) {
    return fail(c, IMPROV_ETIMEOUT, "stage %s did not answer within %d ms", c->stage,
                c->timeout_ms);
  }
  return fail_nats(c, s, "sending a directive");
}

/* improv_send's and improv_send_as's one path: checks the directive and sends it on the
   director's subject (ACTOR NULL) or on ACTOR's, improv.<stage>.direct.<ACTOR encoded>. */
static int send_directive(improv_client *c, const char *actor, const char *directive) {
  if (!c) return IMPROV_EARGUMENT;
  if (!c->connection) return fail(c, IMPROV_ECONNECT, "not connected");
  if (!directive || !*directive) return fail(c, IMPROV_EARGUMENT, "an empty directive");
  size_t n = strnlen(directive, IMPROV_MAX_DIRECTIVE + 1);
  if (n > IMPROV_MAX_DIRECTIVE) {
    return fail(c, IMPROV_EARGUMENT, "a directive is at most %d bytes", IMPROV_MAX_DIRECTIVE);
  }
  if (!utf8((const unsigned char *)directive, n)) {
    return fail(c, IMPROV_EARGUMENT, "a directive is text in UTF-8");
  }
  char subject[MAX_SUBJECT];
  int at = snprintf(subject, sizeof subject, "improv.%s.direct", c->stage);
  if (actor) {
    subject[at++] = '.';
    if (strnlen(actor, MAX_NAME + 1) > MAX_NAME ||
        !encode_name(actor, subject + at, sizeof subject - (size_t)at)) {
      return fail(c, IMPROV_EARGUMENT, "an actor's name is 1 to %d bytes", MAX_NAME);
    }
  }
  natsMsg *reply = NULL;
  int code = request(c, subject, directive, n, &reply);
  if (code != 0) return code;
  code = read_reply(c, natsMsg_GetData(reply), natsMsg_GetDataLength(reply));
  natsMsg_Destroy(reply);
  return code;
}

int improv_send(improv_client *c, const char *directive) {
  return send_directive(c, NULL, directive);
}

int improv_send_as(improv_client *c, const char *actor, const char *directive) {
  if (!actor) return fail(c, IMPROV_EARGUMENT, "no actor");
  return send_directive(c, actor, directive);
}

int improv_receive(improv_client *c, int timeout_ms, char *buffer, size_t size) {
  if (!c) return IMPROV_EARGUMENT;
  if (c->handled) return fail(c, IMPROV_EARGUMENT, "events go to the improv_on_event handler");
  if (!c->events) return fail(c, IMPROV_ECONNECT, "not connected");
  if (!buffer && size > 0) return fail(c, IMPROV_EARGUMENT, "no buffer");
  if (timeout_ms < 0 || timeout_ms > MAX_TIMEOUT_MS) {
    return fail(c, IMPROV_EARGUMENT, "a timeout must be 0 to %d ms", MAX_TIMEOUT_MS);
  }
  if (!c->kept) {
    natsStatus s = natsSubscription_NextMsg(&c->kept, c->events, timeout_ms > 0 ? timeout_ms : 1);
    if (s == NATS_TIMEOUT) return 0;
    if (s == NATS_SLOW_CONSUMER) {
      return fail(c, IMPROV_ESLOW, "events were lost: the program read them too slowly");
    }
    if (s != NATS_OK) return fail_nats(c, s, "receiving");
  }
  int length = natsMsg_GetDataLength(c->kept);
  if (size <= (size_t)length) {
    return fail(c, IMPROV_EBUFFER, "the next event needs a buffer of %d bytes; it is kept",
                length + 1);
  }
  memcpy(buffer, natsMsg_GetData(c->kept), (size_t)length);
  buffer[length] = '\0';
  natsMsg_Destroy(c->kept);
  c->kept = NULL;
  return length;
}

static void on_message(natsConnection *connection, natsSubscription *subscription, natsMsg *message,
                       void *closure) {
  (void)connection, (void)subscription;
  improv_client *c = closure;
  /* nats.c ends every payload it receives with a NUL: the handler reads it in place. */
  c->handler(natsMsg_GetData(message), (size_t)natsMsg_GetDataLength(message), c->user);
  natsMsg_Destroy(message);
}

/* Stops improv_on_event's handler: once this returns, it runs no more (a drain waits for the
   call that runs, bounded by the client's timeout). */
static void stop_handler(improv_client *c) {
  if (!c->handled) return;
  if (natsSubscription_Drain(c->handled) == NATS_OK) {
    natsSubscription_WaitForDrainCompletion(c->handled, c->timeout_ms);
  }
  natsSubscription_Destroy(c->handled);
  c->handled = NULL;
}

int improv_on_event(improv_client *c, improv_event_handler handler, void *user) {
  if (!c) return IMPROV_EARGUMENT;
  if (!c->connection) return fail(c, IMPROV_ECONNECT, "not connected");
  stop_handler(c);
  natsSubscription_Unsubscribe(c->events);
  natsSubscription_Destroy(c->events);
  c->events = NULL;
  c->handler = handler;
  c->user = user;
  natsStatus s =
      handler
          ? natsConnection_Subscribe(&c->handled, c->connection, c->events_subject, on_message, c)
          : natsConnection_SubscribeSync(&c->events, c->connection, c->events_subject);
  if (s == NATS_OK) s = natsConnection_FlushTimeout(c->connection, c->timeout_ms);
  if (s != NATS_OK) return fail_nats(c, s, "listening to the stage");
  return 0;
}

size_t improv_pending_size(const improv_client *c) {
  return c && c->kept ? (size_t)natsMsg_GetDataLength(c->kept) + 1 : 0;
}

int improv_property(improv_client *c, const char *owner, const char *name, char *buffer,
                    size_t size) {
  if (!c) return IMPROV_EARGUMENT;
  if (!c->connection) return fail(c, IMPROV_ECONNECT, "not connected");
  if (!owner || !name || !buffer || size == 0)
    return fail(c, IMPROV_EARGUMENT, "no name or buffer");
  char who[3 * MAX_NAME + 1], what[3 * MAX_NAME + 1];
  if (strlen(owner) > MAX_NAME || strlen(name) > MAX_NAME || !encode_name(owner, who, sizeof who) ||
      !encode_name(name, what, sizeof what)) {
    return fail(c, IMPROV_EARGUMENT, "a name is 1 to %d bytes", MAX_NAME);
  }
  natsStatus s = NATS_OK;
  if (!c->bucket) {
    jsOptions options;
    jsOptions_Init(&options);
    options.Wait = c->timeout_ms;
    char bucket[MAX_STAGE + 8];
    snprintf(bucket, sizeof bucket, "improv_%s", c->stage);
    s = natsConnection_JetStream(&c->jetstream, c->connection, &options);
    if (s == NATS_OK) s = js_KeyValue(&c->bucket, c->jetstream, bucket);
    if (s == NATS_NOT_FOUND) {
      return fail(c, IMPROV_ENOSTAGE, "stage %s has no blackboard on this server", c->stage);
    }
    if (s != NATS_OK) return fail_nats(c, s, "opening the blackboard");
  }
  char key[6 * MAX_NAME + 32];
  snprintf(key, sizeof key, "actor.%s.property.%s", who, what);
  kvEntry *entry = NULL;
  s = kvStore_Get(&entry, c->bucket, key);
  if (s == NATS_NOT_FOUND) {
    return fail(c, IMPROV_ENOTFOUND, "%s has no property \"%s\"", owner, name);
  }
  if (s != NATS_OK) return fail_nats(c, s, "reading the blackboard");
  /* The key holds {"value":V, …}: V is the answer (other fields, such as "node", are not). */
  const char *start = NULL, *end = NULL;
  int code;
  if (improv__json_field(kvEntry_ValueString(entry), "value", &start, &end) != 0) {
    code = fail(c, IMPROV_EOTHER, "the blackboard holds a value this library cannot read");
  } else {
    const int length = (int)(end - start);
    if (size <= (size_t)length) {
      code = fail(c, IMPROV_EBUFFER, "the value needs a buffer of %d bytes", length + 1);
    } else {
      memcpy(buffer, start, (size_t)length);
      buffer[length] = '\0';
      code = length;
    }
  }
  kvEntry_Destroy(entry);
  return code;
}

const char *improv_error(const improv_client *c) {
  if (!c) return kNoClient;
  return c->error;
}

void improv_close(improv_client *c) {
  if (!c) return;
  natsMsg_Destroy(c->kept);
  kvStore_Destroy(c->bucket);
  jsCtx_Destroy(c->jetstream);
  natsSubscription_Destroy(c->events);
  natsSubscription_Destroy(c->replies);
  stop_handler(c);
  if (c->connection) natsConnection_Close(c->connection);
  natsConnection_Destroy(c->connection);
  free(c);
}
