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

static void expect(const char *what, const char *want, const char *fmt, const char *arg)
{
    said s = {0, FT_BATCH_MSG_INFO, ""};
    ft_batch_options o;
    ft_batch_options_defaults(&o);
    o.message = take;
    o.user = &s;
    ft_batch_error(&o, fmt, arg);
    ftt_check(s.n == 1 && s.kind == FT_BATCH_MSG_ERROR && strcmp(s.text, want) == 0,
              "%s: one error line \"%s\" (got %d, \"%s\")", what, want, s.n, s.text);
}

int main(void)
{
    expect("plain", "floqtrack: unknown option --x", "floqtrack: unknown option %s\n", "--x");
    expect("no trailing newline", "abc", "%s", "abc");
    expect("control characters", "a\\nb\\tc\\x1b[31m", "%s\n", "a\nb\tc\x1b[31m");
    expect("not UTF-8", "caf\\xe9", "%s", "caf\xe9");
    expect("UTF-8 kept", "caf\xc3\xa9", "%s", "caf\xc3\xa9");
    ft_batch_error(NULL, "%s", "nothing"); /* no options: dropped */
    ft_batch_options o;
    ft_batch_options_defaults(&o);
    ft_batch_error(&o, "%s", "nothing"); /* no message function: dropped */
    ftt_check(1, "no options or no message function: nothing said, no crash");
    return ftt_summary("output_message");
}
