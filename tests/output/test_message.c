/* tests/output — ft_batch_error (src/output/message.c), the public face of the library's error
 * lines: one message of kind ERROR to the options' message function, its trailing newline
 * dropped, newline, tab, ESC and bytes that are not UTF-8 escaped (\n, \t, \xHH) so that it
 * stays one line, valid UTF-8 passed through; nothing (and no crash) without options or a
 * message function. */
#include "floqtrack/floqtrack.h"
#include "testutil.h"

typedef struct said {
    int n;
    ft_batch_message_kind kind;
    char text[256];
} said;

static void take(ft_batch_message_kind kind, const char *text, void *user)
{
    said *s = user;
    s->n++;
    s->kind = kind;
    snprintf(s->text, sizeof s->text, "%s", text);
}

/* The options whose message function collects into s. */
static ft_batch_options collecting(said *s)
{
    ft_batch_options o;
    ft_batch_options_defaults(&o);
    o.message = take;
    o.user = s;
    return o;
}

static void expect(const char *what, const char *want, const said *s)
{
    ftt_check(s->n == 1 && s->kind == FT_BATCH_MSG_ERROR && strcmp(s->text, want) == 0,
              "%s: one error line \"%s\" (got %d, \"%s\")", what, want, s->n, s->text);
}

/* A macro, so that each format stays a literal at ft_batch_error (-Wformat=2). */
#define EXPECT(what, want, fmt, arg)                                                              \
    do {                                                                                          \
        said s_ = {0, FT_BATCH_MSG_INFO, ""};                                                     \
        const ft_batch_options o_ = collecting(&s_);                                              \
        ft_batch_error(&o_, fmt, arg);                                                            \
        expect(what, want, &s_);                                                                  \
    } while (0)

int main(void)
{
    EXPECT("plain", "floqtrack: unknown option --x", "floqtrack: unknown option %s\n", "--x");
    EXPECT("no trailing newline", "abc", "%s", "abc");
    EXPECT("control characters", "a\\nb\\tc\\x1b[31m", "%s\n", "a\nb\tc\x1b[31m");
    EXPECT("not UTF-8", "caf\\xe9", "%s", "caf\xe9");
    EXPECT("UTF-8 kept", "caf\xc3\xa9", "%s", "caf\xc3\xa9");
    /* no options, or no message function: the line is dropped; nothing can observe that, so
     * these two calls are checked only by not crashing (no check that cannot fail) */
    ft_batch_error(NULL, "%s", "nothing");
    ft_batch_options o;
    ft_batch_options_defaults(&o);
    ft_batch_error(&o, "%s", "nothing");
    return ftt_summary("output_message");
}
