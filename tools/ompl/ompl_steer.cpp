// Peer for `kinoplan steer`: OMPL's DubinsStateSpace and ReedsSheppStateSpace.
//
// Input (stdin), one query a line:  model radius_m x0 y0 theta0 x1 y1 theta1
//   model is "dubins" or "reeds-shepp".
// Output (stdout), one line a query: length_m word
//   word: OMPL's segment letters (L, S, R, N for none) with p/m from the sign of each
//   segment length (Reeds-Shepp) or plain letters (Dubins).
// With argument --time: also times the length-only calls (distance()) over all queries
// for each model, repeated for at least 1 s of CPU time, and prints ns/query on stderr.
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace ob = ompl::base;

struct Query {
    std::string model;
    double r, x0, y0, t0, x1, y1, t1;
};

static const char letter(int t, bool rs) {
    if (rs) {
        switch (t) {
            case ob::ReedsSheppStateSpace::RS_LEFT: return 'L';
            case ob::ReedsSheppStateSpace::RS_STRAIGHT: return 'S';
            case ob::ReedsSheppStateSpace::RS_RIGHT: return 'R';
            default: return 'N';
        }
    }
    switch (t) {
        case ob::DubinsStateSpace::DUBINS_LEFT: return 'L';
        case ob::DubinsStateSpace::DUBINS_STRAIGHT: return 'S';
        default: return 'R';
    }
}

int main(int argc, char **argv) {
    bool time_it = argc > 1 && std::string(argv[1]) == "--time";
    std::vector<Query> qs;
    std::string line;
    while (std::getline(std::cin, line)) {
        std::istringstream is(line);
        Query q;
        if (!(is >> q.model >> q.r >> q.x0 >> q.y0 >> q.t0 >> q.x1 >> q.y1 >> q.t1)) {
            std::cerr << "bad line: " << line << "\n";
            return 2;
        }
        qs.push_back(q);
    }
    std::map<double, std::shared_ptr<ob::DubinsStateSpace>> dub;
    std::map<double, std::shared_ptr<ob::ReedsSheppStateSpace>> rs;
    for (const Query &q : qs) {
        bool is_rs = q.model == "reeds-shepp";
        std::shared_ptr<ob::SE2StateSpace> space;
        if (is_rs) {
            auto &s = rs[q.r];
            if (!s) s = std::make_shared<ob::ReedsSheppStateSpace>(q.r);
            space = s;
        } else {
            auto &s = dub[q.r];
            if (!s) s = std::make_shared<ob::DubinsStateSpace>(q.r);
            space = s;
        }
        ob::ScopedState<ob::SE2StateSpace> a(space), b(space);
        a->setXY(q.x0, q.y0); a->setYaw(q.t0);
        b->setXY(q.x1, q.y1); b->setYaw(q.t1);
        std::string word;
        double len;
        if (is_rs) {
            auto p = rs[q.r]->reedsShepp(a.get(), b.get());
            for (int i = 0; i < 5; ++i) {
                if (p.type_[i] == ob::ReedsSheppStateSpace::RS_NOP) break;
                word += letter(p.type_[i], true);
                word += p.length_[i] < 0 ? 'm' : 'p';
            }
            len = q.r * p.length();
        } else {
            auto p = dub[q.r]->dubins(a.get(), b.get());
            for (int i = 0; i < 3; ++i) word += letter(p.type_[i], false);
            len = q.r * p.length();
        }
        std::printf("%.17g %s\n", len, word.c_str());
    }
    if (time_it) {
        for (const char *model : {"dubins", "reeds-shepp"}) {
            std::vector<std::pair<ob::ScopedState<ob::SE2StateSpace>, ob::ScopedState<ob::SE2StateSpace>>> pairs;
            std::shared_ptr<ob::SE2StateSpace> space;
            double r = qs.empty() ? 1.0 : qs[0].r;
            if (std::string(model) == "dubins") space = std::make_shared<ob::DubinsStateSpace>(r);
            else space = std::make_shared<ob::ReedsSheppStateSpace>(r);
            std::vector<ob::State *> from, to;
            for (const Query &q : qs) {
                ob::State *a = space->allocState(), *b = space->allocState();
                a->as<ob::SE2StateSpace::StateType>()->setXY(q.x0, q.y0);
                a->as<ob::SE2StateSpace::StateType>()->setYaw(q.t0);
                b->as<ob::SE2StateSpace::StateType>()->setXY(q.x1, q.y1);
                b->as<ob::SE2StateSpace::StateType>()->setYaw(q.t1);
                from.push_back(a); to.push_back(b);
            }
            double sum = 0.0;
            long n = 0;
            // Process CPU time (std::clock), so that a loaded machine inflates it less.
            std::clock_t c0 = std::clock();
            double el = 0.0;
            do {
                for (size_t i = 0; i < from.size(); ++i) sum += space->distance(from[i], to[i]);
                n += from.size();
                el = double(std::clock() - c0) / CLOCKS_PER_SEC;
            } while (el < 1.0);
            std::fprintf(stderr, "ompl %s distance: %.1f ns/query CPU (%ld queries, radius %g, checksum %.6g)\n",
                         model, 1e9 * el / n, n, r, sum / n * from.size());
            for (auto *s : from) space->freeState(s);
            for (auto *s : to) space->freeState(s);
        }
    }
    return 0;
}
