// floqtrack example in C++: the public headers compile as C++ (ft_complex is
// std::complex<double> there), and a study runs through the library's runner.
//
//   c++ -std=c++17 cpp_example.cpp $(pkg-config --cflags --libs floqtrack) -o cpp_example
#include <floqtrack/floqtrack.h>

#include <complex>
#include <cstdio>
#include <string>

// The classic study's folder as `floqtrack run studies/classic.yaml -o DIR --no-plot` writes it.
static ft_batch_options folder_options(const char *dir)
{
    ft_batch_options o;
    ft_batch_options_defaults(&o);
    o.study = "studies/classic.yaml";
    o.outdir = dir;
    o.no_plot = 1;
    return o;
}

int main(int argc, char **argv)
{
    ft_study_set set;
    ft_diag diag;
    if (ft_study_load("studies/classic.yaml", nullptr, 0, &set, &diag) != FT_OK)
        return 1;
    ft_run *run = nullptr;
    if (ft_run_case(&run, &set.cases[0].study, nullptr) != FT_OK) {
        std::fprintf(stderr, "%s\n", ft_errmsg());
        return 1;
    }
    const ft_figure *f = ft_run_find_figure(run, "bands.cut_on_hz");
    std::printf("%s = %g %s\n", f->name, f->value, f->unit);
    // a complex result across the C interface: the pad-sleeper-ballast chain's static stiffness
    const ft_complex k = ft_support_point_stiffness(&set.cases[0].study.support, 0.0);
    const std::string what = k.real() > 0.0 && k.imag() > 0.0 ? "ok" : "wrong";
    std::printf("support stiffness %.6g%+.6gi N/m (%s)\n", k.real(), k.imag(), what.c_str());
    ft_run_destroy(run);
    ft_study_set_free(&set);
    // the whole study into a folder through the library alone (floqtrack/batch.h)
    const ft_batch_options o = folder_options(argc > 1 ? argv[1] : "out/classic-cpp");
    const bool written = ft_batch_run(&o) == FT_BATCH_OK;
    std::printf("%s: %s\n", o.outdir, written ? "written" : "failed");
    return what == "ok" && written ? 0 : 1;
}
