/*
 * compare_csv: checks that two probe CSV files agree where they overlap.
 *
 *   compare_csv REFERENCE.csv CANDIDATE.csv [REL_TOL]
 *
 * Both files have a header `time,<names>`. Every row of CANDIDATE must have a row of
 * REFERENCE at the same time (to 1e-12 s), and every column of CANDIDATE must exist in
 * REFERENCE; the values must agree to |a - b| <= REL_TOL * max(|a|, |b|) (default 1e-12;
 * 0 asks for bit-identical values). Prints the largest difference seen per column.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_COLS 64
#define MAX_LINE 8192

typedef struct {
    int ncols;
    char *names[MAX_COLS];
    long nrows;
    double *data; /* nrows * ncols, row-major; column 0 is time */
} table;

static int split(char *line, char **fields, int max)
{
    int n = 0;
    char *tok = strtok(line, ",\r\n");
    while (tok != NULL && n < max) {
        fields[n++] = tok;
        tok = strtok(NULL, ",\r\n");
    }
    return n;
}

static int load(const char *path, table *t)
{
    char line[MAX_LINE];
    char *fields[MAX_COLS];
    long cap = 1024;
    int i;
    FILE *f = fopen(path, "r");
    memset(t, 0, sizeof *t);
    if (f == NULL) {
        perror(path);
        return 1;
    }
    if (fgets(line, sizeof line, f) == NULL) {
        fprintf(stderr, "%s: empty file\n", path);
        fclose(f);
        return 1;
    }
    t->ncols = split(line, fields, MAX_COLS);
    if (t->ncols < 2 || strcmp(fields[0], "time") != 0) {
        fprintf(stderr, "%s: the header must be time,<names>\n", path);
        fclose(f);
        return 1;
    }
    for (i = 0; i < t->ncols; ++i) {
        t->names[i] = (char *)malloc(strlen(fields[i]) + 1);
        strcpy(t->names[i], fields[i]);
    }
    t->data = (double *)malloc(sizeof(double) * (size_t)(cap * t->ncols));
    while (fgets(line, sizeof line, f) != NULL) {
        int n = split(line, fields, MAX_COLS);
        if (n == 0) {
            continue;
        }
        if (n != t->ncols) {
            fprintf(stderr, "%s: row %ld has %d fields, the header %d\n", path, t->nrows + 2, n,
                    t->ncols);
            fclose(f);
            return 1;
        }
        if (t->nrows == cap) {
            cap *= 2;
            t->data = (double *)realloc(t->data, sizeof(double) * (size_t)(cap * t->ncols));
        }
        for (i = 0; i < n; ++i) {
            char *end = NULL;
            t->data[t->nrows * t->ncols + i] = strtod(fields[i], &end);
            if (end == fields[i]) {
                fprintf(stderr, "%s: row %ld: `%s` is not a number\n", path, t->nrows + 2,
                        fields[i]);
                fclose(f);
                return 1;
            }
        }
        ++t->nrows;
    }
    fclose(f);
    return 0;
}

static void release(table *t)
{
    int i;
    for (i = 0; i < t->ncols; ++i) {
        free(t->names[i]);
    }
    free(t->data);
}

int main(int argc, char **argv)
{
    table ref, cand;
    double tol = 1e-12;
    int col_in_ref[MAX_COLS];
    double worst[MAX_COLS];
    long r, j = 0, bad = 0;
    int c, rc = 0;

    if (argc < 3 || argc > 4) {
        fprintf(stderr, "usage: %s REFERENCE.csv CANDIDATE.csv [REL_TOL]\n", argv[0]);
        return 2;
    }
    if (argc == 4) {
        tol = strtod(argv[3], NULL);
    }
    if (load(argv[1], &ref) || load(argv[2], &cand)) {
        return 1;
    }
    for (c = 1; c < cand.ncols; ++c) {
        int k;
        col_in_ref[c] = -1;
        worst[c] = 0.0;
        for (k = 1; k < ref.ncols; ++k) {
            if (strcmp(ref.names[k], cand.names[c]) == 0) {
                col_in_ref[c] = k;
            }
        }
        if (col_in_ref[c] < 0) {
            fprintf(stderr, "column `%s` of %s is not in %s\n", cand.names[c], argv[2], argv[1]);
            rc = 1;
        }
    }
    if (cand.nrows == 0) {
        fprintf(stderr, "%s has no rows\n", argv[2]);
        rc = 1;
    }
    for (r = 0; r < cand.nrows && rc == 0; ++r) {
        const double *row = &cand.data[r * cand.ncols];
        const double *match;
        /* both files are sorted by time: walk the reference forward */
        while (j < ref.nrows && ref.data[j * ref.ncols] < row[0] - 1e-12) {
            ++j;
        }
        if (j == ref.nrows || fabs(ref.data[j * ref.ncols] - row[0]) > 1e-12) {
            fprintf(stderr, "t = %.17g (row %ld of %s) is not a time of %s\n", row[0], r + 2,
                    argv[2], argv[1]);
            rc = 1;
            break;
        }
        match = &ref.data[j * ref.ncols];
        for (c = 1; c < cand.ncols; ++c) {
            double a = row[c], b = match[col_in_ref[c]];
            double d = fabs(a - b);
            if (d > worst[c]) {
                worst[c] = d;
            }
            if (!(d <= tol * fmax(fabs(a), fabs(b))) && !(a == b)) {
                if (bad < 10) {
                    fprintf(stderr, "t = %.17g: %s = %.17g here, %.17g in the reference\n", row[0],
                            cand.names[c], a, b);
                }
                ++bad;
            }
        }
    }
    if (rc == 0) {
        printf("compared %ld rows of %s with %s (relative tolerance %g)\n", cand.nrows, argv[2],
               argv[1], tol);
        for (c = 1; c < cand.ncols; ++c) {
            printf("  %-10s largest |difference| %.3g\n", cand.names[c], worst[c]);
        }
        if (bad > 0) {
            fprintf(stderr, "%ld values differ\n", bad);
            rc = 1;
        }
    }
    release(&ref);
    release(&cand);
    return rc;
}
