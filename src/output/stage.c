/* floqtrack — commit set: several result files written to temporaries, renamed together. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "output/output.h"
#include "util/util.h"

typedef struct staged_file {
    char *name;  /* as given */
    char *final; /* dir/name */
    char *tmp;   /* finished temporary, NULL once renamed or removed */
} staged_file;

struct ft__stage {
    char *dir;
    staged_file *files;
    size_t n, cap;
    int spent; /* committed (or commit attempted) */
};

ft__stage *ft__stage_create(const char *dir)
{
    if (!dir || dir[0] == '\0')
        return NULL;
    ft__stage *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    s->dir = ft__strdup(dir);
    if (!s->dir) {
        free(s);
        return NULL;
    }
    return s;
}

size_t ft__stage_count(const ft__stage *stage)
{
    return stage ? stage->n : 0;
}

/* A stage that can still take files or be committed: 1, else 0 with the message in err. */
static int stage_open(const ft__stage *s, char *err, size_t errlen)
{
    if (!s)
        ft__output_seterr(err, errlen, "no stage");
    else if (s->spent)
        ft__output_seterr(err, errlen, "stage for '%s' already committed", s->dir);
    return s && !s->spent;
}

/* Validate name and reserve a slot with dir/name filled in; returns it or NULL (err set). */
static staged_file *new_slot(ft__stage *s, const char *name, char *err, size_t errlen,
                             ft_status *st)
{
    *st = FT_ERR_INVALID;
    if (!stage_open(s, err, errlen))
        return NULL;
    if (!name || name[0] == '\0' || strchr(name, '/') || strcmp(name, ".") == 0 ||
        strcmp(name, "..") == 0) {
        ft__output_seterr(err, errlen, "invalid result file name '%s'", name ? name : "(null)");
        return NULL;
    }
    for (size_t i = 0; i < s->n; ++i) {
        if (strcmp(s->files[i].name, name) == 0) {
            ft__output_seterr(err, errlen, "result file '%s' staged twice", name);
            return NULL;
        }
    }
    *st = FT_ERR_NOMEM;
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 8;
        staged_file *f = realloc(s->files, cap * sizeof *f);
        if (!f) {
            ft__output_seterr(err, errlen, "out of memory");
            return NULL;
        }
        s->files = f;
        s->cap = cap;
    }
    staged_file *f = &s->files[s->n];
    size_t dl = strlen(s->dir), nl = strlen(name);
    f->name = ft__strdup(name);
    f->final = malloc(dl + 1 + nl + 1);
    f->tmp = NULL;
    if (!f->name || !f->final) {
        free(f->name);
        free(f->final);
        ft__output_seterr(err, errlen, "out of memory");
        return NULL;
    }
    memcpy(f->final, s->dir, dl);
    f->final[dl] = '/';
    memcpy(f->final + dl + 1, name, nl + 1);
    *st = FT_OK;
    return f;
}

static ft_status stage_with(ft__stage *s, const char *name, ft__output_emit_fn emit,
                            const void *ctx, char *err, size_t errlen)
{
    ft_status st;
    staged_file *f = new_slot(s, name, err, errlen, &st);
    if (!f)
        return st;
    st = ft__output_write_temp(f->final, emit, ctx, &f->tmp, err, errlen);
    if (st != FT_OK) {
        free(f->name);
        free(f->final);
        return st;
    }
    s->n++;
    return FT_OK;
}

ft_status ft__stage_table(ft__stage *stage, const char *name, const ft_table *table, char *err,
                         size_t errlen)
{
    if (!table) {
        ft__output_seterr(err, errlen, "no table for '%s'", name ? name : "(null)");
        return FT_ERR_INVALID;
    }
    char msg[512];
    ft_status st = ft__table_check_finite(table, msg, sizeof msg);
    if (st != FT_OK) {
        ft__output_seterr(err, errlen, "%s: %s", name ? name : "(null)", msg);
        return st;
    }
    return stage_with(stage, name, ft__table_emit_csv, table, err, errlen);
}

ft_status ft__stage_text(ft__stage *stage, const char *name, const char *text, size_t len,
                        char *err, size_t errlen)
{
    if (!text && len > 0) {
        ft__output_seterr(err, errlen, "no text for '%s'", name ? name : "(null)");
        return FT_ERR_INVALID;
    }
    ft__output_text ctx = {text ? text : "", len};
    return stage_with(stage, name, ft__output_emit_text, &ctx, err, errlen);
}

ft_status ft__stage_emit(ft__stage *stage, const char *name, ft__output_emit_fn emit,
                        const void *ctx, char *err, size_t errlen)
{
    return stage_with(stage, name, emit, ctx, err, errlen);
}

ft_status ft__stage_commit(ft__stage *stage, char *err, size_t errlen)
{
    if (!stage_open(stage, err, errlen))
        return FT_ERR_INVALID;
    stage->spent = 1;
    ft_status st = FT_OK;
    size_t done = 0;
    for (size_t i = 0; i < stage->n; ++i) {
        staged_file *f = &stage->files[i];
        if (st == FT_OK) {
            char msg[1024];
            st = ft__output_rename_into_place(f->tmp, f->final, msg, sizeof msg);
            if (st == FT_OK)
                ++done;
            else
                ft__output_seterr(err, errlen, "%s (%zu of %zu result files already in place)",
                                 msg, done, stage->n);
        } else {
            unlink(f->tmp);
        }
        free(f->tmp);
        f->tmp = NULL;
    }
    return st;
}

void ft__stage_destroy(ft__stage *stage)
{
    if (!stage)
        return;
    for (size_t i = 0; i < stage->n; ++i) {
        if (stage->files[i].tmp) {
            unlink(stage->files[i].tmp);
            free(stage->files[i].tmp);
        }
        free(stage->files[i].name);
        free(stage->files[i].final);
    }
    free(stage->files);
    free(stage->dir);
    free(stage);
}
