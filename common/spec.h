/* spec.h - case-spec language: "[section]" / "[section NAME]" headers, "key = value" lines,
 * "#" comments, SI units.
 *
 * Every key is described once in the table of spec.c (name, type, unit, range, default or
 * required, help).  That table drives parsing, validation, the "--set section.key=value"
 * overrides, the fully resolved spec written with every output (defaults filled in), and the
 * generated key reference cases/README.md.  Problems are collected, never fatal one at a time:
 * the caller prints them all ("file:line: message") and exits with code 2.
 */
#ifndef MF_SPEC_H
#define MF_SPEC_H

#include <stdio.h>

#include "err.h"

typedef enum { SPEC_REAL, SPEC_INT, SPEC_BOOL, SPEC_ENUM, SPEC_VEC, SPEC_STR, SPEC_ENUMLIST } spec_type;

#define SPEC_RUNTIME 1u /* the solver may override it with --set (no re-preprocessing needed) */
/* A [structure] key of the finite-element model: required (or defaulted) only for the elastic
 * kinds (wall, baffle).  A rigid structure (kind = rigid: particles only) has no finite
 * elements, so spec_finish() neither requires nor defaults it there, and refuses it when given. */
#define SPEC_ELASTIC 2u

typedef struct spec_keydef {
    const char *section; /* section type the key belongs to */
    const char *name;
    spec_type type;
    const char *unit;    /* SI unit, "-" when dimensionless */
    double min, max;     /* inclusive range (REAL, INT, each VEC component) */
    const char *def;     /* default value text; NULL = required */
    const char *choices; /* ENUM / ENUMLIST: "a|b|c" */
    unsigned flags;
    const char *help;
} spec_keydef;

typedef struct spec_secdef {
    const char *name;
    int named;    /* 1: "[name LABEL]", may repeat with distinct labels; 0: at most once */
    const char *help;
} spec_secdef;

#define SPEC_VEC_MAX 4
#define SPEC_NAME_MAX 64

typedef struct spec_value {
    int set;         /* 1 when given in the file or by --set, 0 when the default applies */
    int bad;         /* given, but invalid (already reported: not "missing" too) */
    int line;        /* line in the file, 0 for --set or defaults */
    char *text;      /* value text as written (or the default) */
    double v[SPEC_VEC_MAX]; /* REAL, INT, BOOL (0/1), ENUM (index), VEC components, ENUMLIST indices */
    int n;           /* number of VEC / ENUMLIST components */
} spec_value;

typedef struct spec_section {
    int def;                    /* index into the section table */
    char name[SPEC_NAME_MAX];   /* label of a named section, "" otherwise */
    int line;
    spec_value *vals;           /* one per key of the whole key table (only its section's are used) */
} spec_section;

typedef struct spec {
    char file[512];
    int nsec, capsec;
    spec_section *sec;
    int nerr, caperr;
    char **errs;                /* collected "file:line: message" lines */
} spec;

/* The tables (for docs and tests). */
const spec_keydef *spec_keys(int *n);
const spec_secdef *spec_sections(int *n);

/* Parse text (file name used in messages).  Syntax and type errors are collected in s->errs;
 * returns MF_EINPUT if any, MF_ENOMEM on allocation failure.  s must be zeroed first. */
mf_status spec_parse_text(spec *s, const char *file, const char *text, mf_err *e);
/* Read and parse a file (MF_EIO when it cannot be read). */
mf_status spec_parse_file(spec *s, const char *path, mf_err *e);
/* Apply one "section[.label].key=value" override.  runtime_only: refuse keys without
 * SPEC_RUNTIME (the solver's --set).  Errors are collected like parse errors. */
void spec_apply_set(spec *s, const char *assignment, int runtime_only);
/* Fill defaults of every present section and add missing required keys to the errors
 * (SPEC_ELASTIC keys of a rigid structure: neither, and an error when given). */
void spec_finish(spec *s);

/* Record a problem "file:line: message" (line 0: "file: message"). */
void spec_error(spec *s, int line, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Look-ups after a successful parse.  secname is the section type; label "" for singletons. */
int spec_count(const spec *s, const char *secname);                 /* instances of a type */
const spec_section *spec_nth(const spec *s, const char *secname, int i);
const spec_value *spec_get(const spec *s, const spec_section *sec, const char *key);
int spec_keyline(const spec *s, const spec_section *sec, const char *key); /* best line for messages */

/* The fully resolved spec (every key of every present section, defaults filled in), as a
 * malloc'd string in canonical order.  Parsing it again gives the same values. */
char *spec_resolved_text(const spec *s);

/* Markdown reference of every section and key (cases/README.md's generated part). */
void spec_write_reference(FILE *f);

/* Print all collected errors to stderr, prefixed by prog. */
void spec_print_errors(const spec *s, const char *prog);

void spec_release(spec *s);

/* 64-bit FNV-1a hash of a string: identifies a model/spec in checkpoints. */
unsigned long long spec_hash(const char *text);

#endif
