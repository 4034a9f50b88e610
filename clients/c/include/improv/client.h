/* The Improv client library: a C program directs the actors of a running Improv stage and hears
 * what happens on it, knowing nothing of Improv but the names of actors, actions and scripts
 * (the paper's "Communicating with Improv Actors From Outside The System"). It speaks only the
 * NATS subjects docs/NETWORK.md documents, so it works against any node of a stage.
 *
 *     improv_client *c = NULL;
 *     if (improv_connect("nats://127.0.0.1:4222", "lobby", &c) != 0) {
 *       fprintf(stderr, "%s\n", improv_error(c));
 *     } else if (improv_send(c, "Gregor \"Sit\"") != 0) {
 *       fprintf(stderr, "%s\n", improv_error(c));
 *     }
 *     char event[4096];
 *     while (improv_receive(c, 1000, event, sizeof event) > 0) puts(event);
 *     improv_close(c);
 *
 * Every function returns 0 (or a length) on success and a negative IMPROV_E* code on failure,
 * the reason then in improv_error(). A client may be used by one thread at a time; use one
 * client per thread to direct a stage from several. Nothing here blocks for longer than its
 * timeout, whatever the server or the stage does. C99 and C++. */
#ifndef IMPROV_CLIENT_H
#define IMPROV_CLIENT_H

#include <stddef.h>

#if defined(_WIN32)
#define IMPROV_API
#elif defined(__GNUC__)
#define IMPROV_API __attribute__((visibility("default")))
#else
#define IMPROV_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

typedef struct improv_client improv_client;

/* The error codes (negative, so that a length or 0 is never one). */
enum {
  IMPROV_EARGUMENT = -1, /* a NULL, empty, malformed or too long argument */
  IMPROV_ECONNECT = -2,  /* no NATS server at the URL, or the connection was lost for good */
  IMPROV_ENOSTAGE = -3,  /* no node of the stage answered: it is not running */
  IMPROV_EREFUSED = -4,  /* the stage refused the directive; improv_error() says why */
  IMPROV_ETIMEOUT = -5,  /* the stage did not answer in time */
  IMPROV_EBUFFER = -6,   /* the buffer is too small for the next event, which is kept */
  IMPROV_EDENIED = -7,   /* the server's permissions do not allow it (a secured stage) */
  IMPROV_EMEMORY = -8,   /* out of memory */
  IMPROV_ENOTFOUND = -9, /* the blackboard holds no such property */
  IMPROV_EOTHER = -10,   /* anything else; improv_error() says what */
  IMPROV_ESLOW = -11     /* events were lost, read too slowly; receiving goes on */
};

/* The longest directive a stage takes, in bytes (docs/NETWORK.md). */
#define IMPROV_MAX_DIRECTIVE 4096

/* How to connect, for improv_connect_with(). Zero it (or use improv_options_init) and set what
 * you need; every pointer may be NULL. */
typedef struct improv_options {
  const char *url;              /* "nats://host:port"; NULL: nats://127.0.0.1:4222 */
  const char *stage;            /* the stage's name, 1 to 64 bytes; any byte but a letter, a
                                   digit, '-' or '_' becomes '_', as improv serve spells it */
  const char *credentials_file; /* a file of `improv creds`, or a NATS .creds file */
  const char *user, *password;  /* or a user and password */
  const char *token;            /* or a token */
  const char *actor;            /* receive only this actor's events; NULL: every actor's */
  int timeout_ms;               /* for connecting and for each directive's answer; 0: 2000 */
} improv_options;

IMPROV_API void improv_options_init(improv_options *options);

/* 0 when connected to stage STAGE through the NATS server at URL; otherwise an error code, and
 *client (when not NULL) holds the reason for improv_error(). */
IMPROV_API int improv_connect(const char *url, const char *stage, improv_client **client);
/* The same, with credentials, an actor filter and a timeout. */
IMPROV_API int improv_connect_with(const improv_options *options, improv_client **client);

/* Sends one directive, e.g. "Gregor Sit". 0 when the stage accepted it; otherwise it was refused
   or not answered, and improv_error() says why (the stage's positioned message for a bad one). */
IMPROV_API int improv_send(improv_client *client, const char *directive);
/* Sends one directive as the player of ACTOR: on improv.<stage>.direct.<ACTOR> (docs/NETWORK.md,
   "directing one actor"), the only subject a player's credential (`improv creds --player
   ACTOR`) may direct on; improv_send's subject is the director's. The node that runs ACTOR's
   mind answers as for improv_send, and holds the directive to a player's rules: one about
   another actor, one that cues, or one that sets a property not ACTOR's own is refused
   (IMPROV_EREFUSED, the stage's reason in improv_error()). A subject the credentials do not
   allow is IMPROV_EDENIED at once. ACTOR is the name as the scene spells it ("Otto"). */
IMPROV_API int improv_send_as(improv_client *client, const char *actor, const char *directive);

/* Waits up to timeout_ms for the next event of the stage and writes it, NUL-terminated, as the
   JSON object TRACE.md defines. Returns its length, 0 when none came in time, < 0 on an error
   (a buffer too small is an error that loses no event). */
IMPROV_API int improv_receive(improv_client *client, int timeout_ms, char *buffer, size_t size);
/* The bytes (with the NUL) the event kept by a buffer too small needs; 0 when none is kept. */
IMPROV_API size_t improv_pending_size(const improv_client *client);

/* The callback form: HANDLER(event, length, user) is called for every event from now on, on a
   thread of the library, one event at a time, EVENT NUL-terminated and valid during the call
   only (events it receives are not also given to improv_receive). A NULL HANDLER stops it. */
typedef void (*improv_event_handler)(const char *event, size_t length, void *user);
IMPROV_API int improv_on_event(improv_client *client, improv_event_handler handler, void *user);

/* One field of an event, by name ("actor", "event", "action", "t", ...: docs/TRACE.md). The text
   of a field that holds one, NUL-terminated into BUFFER: its length, IMPROV_ENOTFOUND when the
   event has no such field or it holds no text, IMPROV_EBUFFER when it does not fit, and
   IMPROV_EARGUMENT when EVENT is not a JSON object. */
IMPROV_API int improv_event_text(const char *event, const char *field, char *buffer, size_t size);
/* The number of a field that holds one, into *NUMBER: 0, or the codes of improv_event_text. */
IMPROV_API int improv_event_number(const char *event, const char *field, double *number);

/* The blackboard's current value of OWNER's property NAME (OWNER an actor's name) as JSON,
   NUL-terminated: the V of docs/NETWORK.md's {"value":V} (a number, a "text", {"actor":"Izzy"},
   {"position":[x,y,z]} or null). Returns its length, IMPROV_ENOTFOUND when the blackboard has
   no such key, < 0 on another error. */
IMPROV_API int improv_property(improv_client *client, const char *owner, const char *name,
                               char *buffer, size_t size);

/* The last error's text, never NULL. */
IMPROV_API const char *improv_error(const improv_client *client);
IMPROV_API void improv_close(improv_client *client);

#ifdef __cplusplus
}
#endif

#endif /* IMPROV_CLIENT_H */
