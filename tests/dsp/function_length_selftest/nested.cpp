// Fixture of tests/dsp/function_length.py: a namespace, a class, a constructor's
// initialiser list and a lambda; only Counter::add is over 60 lines (66, its lambda in it).
#include <string>
namespace fixture {
class Counter {
public:
    explicit Counter(int start) : n_(start), name_{"counter {"} {}
    int get() const noexcept { return n_; }
    int add(int k);
private:
    int n_;
    std::string name_;
};

int Counter::add(int k) {
    auto step = [&](int n) {
        n += 1;
        n += 2;
        n += 3;
        n += 4;
        n += 5;
        n += 6;
        n += 7;
        n += 8;
        n += 9;
        n += 10;
        n += 11;
        n += 12;
        n += 13;
        n += 14;
        n += 15;
        n += 16;
        n += 17;
        n += 18;
        n += 19;
        n += 20;
        n += 21;
        n += 22;
        n += 23;
        n += 24;
        n += 25;
        n += 26;
        n += 27;
        n += 28;
        n += 29;
        n += 30;
        n += 31;
        n += 32;
        n += 33;
        n += 34;
        n += 35;
        n += 36;
        n += 37;
        n += 38;
        n += 39;
        n += 40;
        n += 41;
        n += 42;
        n += 43;
        n += 44;
        n += 45;
        n += 46;
        n += 47;
        n += 48;
        n += 49;
        n += 50;
        n += 51;
        n += 52;
        n += 53;
        n += 54;
        n += 55;
        n += 56;
        n += 57;
        n += 58;
        n += 59;
        n += 60;
        n += 61;
        return n;
    };
    n_ += step(k);
    return n_;
}
}  // namespace fixture
